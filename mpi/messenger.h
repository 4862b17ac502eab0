// The Messenger of an MPI job (engine/experiment/sweep_scheduler.h) over the MPI module
// (mpi/module.h), which it opens. Links no MPI itself.
#pragma once

#include <memory>

#include "engine/experiment/sweep_scheduler.h"

struct RulelabMpiFunctions;  // mpi/module.h

namespace rulelab::mpi {

// Whether this process was started by an MPI launcher (mpirun, mpiexec, srun with PMIx): Open
// MPI's OMPI_COMM_WORLD_SIZE, PMIx's PMIX_RANK or PMI's PMI_SIZE is set.
bool LaunchedByMpi();

class MpiMessenger : public Messenger {
 public:
  // Opens the module and initialises MPI. Fails with kIo when the module is missing (this
  // build has no MPI, or it is elsewhere: RULELAB_MPI_MODULE), kInternal when MPI fails.
  static Result<std::unique_ptr<MpiMessenger>> Open();
  ~MpiMessenger() override;  // MPI_Finalize, unless Abort was called

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  Status Send(int to, int tag, std::string_view bytes) override;
  Result<std::optional<Message>> Poll() override;
  // Polls, sleeping 50 µs growing to 2 ms between polls: a waiting rank takes no core from
  // the ranks that compute (MPI's own blocking receive spins).
  Result<Message> Receive(int from) override;
  // Ends the whole job (every rank) with `code`. Does not return.
  [[noreturn]] void Abort(int code);

 private:
  MpiMessenger() = default;
  const ::RulelabMpiFunctions* f_ = nullptr;
  int rank_ = 0, size_ = 1;
};

}  // namespace rulelab::mpi
