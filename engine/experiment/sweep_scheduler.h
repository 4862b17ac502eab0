// Handing out a sweep's (cell, run) pairs (issue 17, docs/sweeps.md): dynamic load balancing
// over local threads and, under MPI, over the job's other ranks.
//
// One coordinator (the process that gathers: rank 0) holds the pairs still to do, in order.
// Each worker asks for a pair, runs it and sends back its text (RunRecordsText), which is also
// its request for the next; runs of different length thus spread themselves. A worker rank
// holds one pair more than it runs, so that it never waits for the round trip, except near
// the end (no more pairs left than workers), where each gets one at a time. The coordinator
// hands every result to a sink on its own thread, in arrival order; what the sink writes
// (sweep.h) does not depend on that order. The coordinator runs pairs on `local_jobs` threads
// of its own as well.
//
// The protocol (tags below), over a Messenger (the MPI module, mpi/, or none):
//   worker → 0: kReady (nothing) twice, then kResult ("<cell> <run>\n<text>") or kFailed
//               ("<cell> <run>\n<message>") per pair
//   0 → worker: kAssign ("<cell> <run>") or, once every pair is done, kStop
// A worker that receives kStop returns. Messages before these (the spec) are the caller's.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/result.h"

namespace rulelab {

struct SweepPair {
  int cell = 0;
  int run = 0;
};

// Byte messages between the processes of one job, addressed by rank. Implementations need not
// be thread-safe: the scheduler calls them from one thread per process.
class Messenger {
 public:
  struct Message {
    int from = 0;
    int tag = 0;
    std::string bytes;
  };
  virtual ~Messenger() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual Status Send(int to, int tag, std::string_view bytes) = 0;
  // The next message from anyone, or none when none has arrived; never blocks.
  virtual Result<std::optional<Message>> Poll() = 0;
  // The next message from `from`, waiting for it (without spinning on a core).
  virtual Result<Message> Receive(int from) = 0;
};

inline constexpr int kSweepSpecTag = 1;  // 0 → worker: the sweep (the caller's message)
inline constexpr int kSweepReadyTag = 2;
inline constexpr int kSweepResultTag = 3;
inline constexpr int kSweepFailedTag = 4;
inline constexpr int kSweepAssignTag = 5;
inline constexpr int kSweepStopTag = 6;

// Runs one pair: its text, or why it failed. Called from several threads at once.
using SweepPairRunner = std::function<Result<std::string>(SweepPair)>;
// Takes one pair's text, on the coordinator's thread (arrival order). A failure stops the
// sweep.
using SweepPairSink = std::function<Status(SweepPair, const std::string&)>;

struct SweepTally {
  int pairs = 0;         // pairs run (and given to the sink)
  int remote_pairs = 0;  // of these, run by other ranks
};

// The coordinator: runs `todo` (in that order) on `local_jobs` threads and the messenger's
// other ranks (none when `messenger` is null), gives each result to `sink`, and when all are
// done sends every other rank kStop. On a failure (a pair's, the sink's or the messenger's) it
// stops handing out pairs, waits for its own threads, and returns the failure naming the pair
// and rank; other ranks are then not stopped (the caller aborts the job).
// REQUIRES: local_jobs >= 1, or local_jobs >= 0 with another rank.
Result<SweepTally> CoordinateSweep(const std::vector<SweepPair>& todo, int local_jobs, const SweepPairRunner& run,
                                   const SweepPairSink& sink, Messenger* messenger);

// A worker rank: asks rank 0 for pairs and runs them until kStop. A pair that fails is
// reported to rank 0 (kFailed), which stops the sweep; the worker then waits for kStop or
// the job's end.
Status WorkSweep(Messenger& messenger, const SweepPairRunner& run);

}  // namespace rulelab
