// A sweep's storage (issue 17, docs/sweeps.md): many experiments ("cells"), each split into its
// runs, and each (cell, run) pair stored on its own as it completes, so that an interrupted
// sweep loses only the pairs in flight and a restart redoes only those.
//
// The output directory:
//   DIR/sweep.json                   the manifest: the sweep as it was asked for, normalised
//                                    (api/sweep_json.h); a restart must ask for the same
//   DIR/cell-NNNN/runs/run-NNNNNN.txt one completed pair (RunRecordsText), written to a temporary
//                                    file and renamed: a pair is done exactly when its file is
//                                    there, so a kill never leaves a torn file counted done
//   DIR/cell-NNNN/steps.csv, planning.csv, summary.json
//                                    the cell's experiment, once all its runs are done (what
//                                    `rulelab experiment` writes for the same spec)
// The run files are the sweep's journal; they are kept after their cell is assembled.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/core/result.h"
#include "engine/experiment/experiment.h"

namespace rulelab {

// A run's records as text, every number exact (%.17g reads back to the same double):
//   rulelab-run 2 <run> <seconds> <steps> <planning records>
//   s <setting> <step> <seconds> <score> <seen> <stored> <rules> <held-out LL|-> <VD|->
//     <log-likelihood> <penalty>
//   p <setting> <step> <episodes> <successes> <mean_steps> <plan_ms> <plan_cpu_ms> <decisions>
//   end
std::string RunRecordsText(const RunRecords& r);
// Reads RunRecordsText back, checking it against the experiment it belongs to (settings in
// range, steps in [1, spec.steps]) and that it is whole (the counts and "end"): kParseError
// naming the line otherwise.
Result<RunRecords> ParseRunRecords(std::string_view text, const ExperimentSpec& spec);

// The directory of one sweep's results (the layout above). Not thread-safe: one writer, the
// process that gathers (rank 0 under MPI).
class SweepStore {
 public:
  // `runs[c]` is cell c's number of runs.
  SweepStore(std::string dir, std::vector<int> runs);

  // Creates DIR and writes the manifest, or, when DIR already has one, checks it is `manifest`
  // byte for byte (kInvalidArgument naming DIR/sweep.json when it differs: another sweep's
  // directory). Removes temporary files an interrupted writer left.
  Status Open(const std::string& manifest);
  // Whether pair (cell, run) is stored.
  bool Done(int cell, int run) const;
  int RunsDone(int cell) const;
  // Stores a completed pair (temporary file, then rename). Fails with kIo naming the file.
  Status Put(int cell, int run, const std::string& text);
  // Cell c's run files' texts in run order. REQUIRES: every run of the cell is Done.
  Result<std::vector<std::string>> CellRuns(int cell) const;
  // Writes DIR/cell-NNNN/<name> (temporary file, then rename).
  Status PutCellFile(int cell, const std::string& name, const std::string& text) const;
  Status PutFile(const std::string& name, const std::string& text) const;  // DIR/<name>
  bool CellFileExists(int cell, const std::string& name) const;
  std::string CellDir(int cell) const;
  std::string RunPath(int cell, int run) const;  // DIR/cell-NNNN/runs/run-NNNNNN.txt
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::vector<int> runs_;
  std::vector<std::vector<bool>> done_;
  std::vector<int> runs_done_;
};

// Writes `text` to `path` through a temporary file in the same directory and a rename, so that
// readers see the old file or the whole new one. Fails with kIo naming the path.
Status WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace rulelab
