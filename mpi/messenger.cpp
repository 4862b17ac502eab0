#include "mpi/messenger.h"

#include <chrono>
#include <cstdlib>
#include <deque>
#include <thread>

#include "mpi/module.h"

namespace rulelab::mpi {

namespace {

bool Set(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0';
}

}  // namespace

bool LaunchedByMpi() { return Set("OMPI_COMM_WORLD_SIZE") || Set("PMIX_RANK") || Set("PMI_SIZE"); }

Result<std::unique_ptr<MpiMessenger>> MpiMessenger::Open() {
  RULELAB_ASSIGN_OR_RETURN(void* entry, ModuleEntryPoint(kMpiModule, "rulelab_mpi_module_functions"));
  auto functions = reinterpret_cast<const RulelabMpiFunctions* (*)()>(entry);
  std::unique_ptr<MpiMessenger> m(new MpiMessenger());
  m->f_ = functions();
  if (m->f_->init(&m->rank_, &m->size_) != 0) {
    return Error::Internal(std::string("MPI cannot start: ") + m->f_->error());
  }
  return m;
}

MpiMessenger::~MpiMessenger() {
  if (f_) f_->finalize();
}

Status MpiMessenger::Send(int to, int tag, std::string_view bytes) {
  if (f_->send(to, tag, bytes.data(), bytes.size()) != 0) {
    return Error::Internal("rank " + std::to_string(rank_) + ": " + f_->error());
  }
  return Status::Ok();
}

Result<std::optional<Messenger::Message>> MpiMessenger::Poll() {
  int from = 0, tag = 0;
  size_t size = 0;
  const int found = f_->probe(&from, &tag, &size);
  if (found < 0) return Error::Internal("rank " + std::to_string(rank_) + ": " + f_->error());
  if (found == 0) return std::optional<Message>();
  Message m{from, tag, std::string(size, '\0')};
  if (f_->receive(from, tag, m.bytes.data(), size) != 0) {
    return Error::Internal("rank " + std::to_string(rank_) + ": " + f_->error());
  }
  return std::optional<Message>(std::move(m));
}

Result<Messenger::Message> MpiMessenger::Receive(int from) {
  auto pause = std::chrono::microseconds(50);
  while (true) {
    RULELAB_ASSIGN_OR_RETURN(std::optional<Message> m, Poll());
    if (m) {
      if (m->from == from) return std::move(*m);
      return Error::Internal("rank " + std::to_string(rank_) + " expected a message from rank " +
                             std::to_string(from) + ", not from rank " + std::to_string(m->from));
    }
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(2000));
  }
}

void MpiMessenger::Abort(int code) {
  f_->abort(code);
  std::_Exit(code);  // MPI_Abort does not return; should it, the process ends all the same
}

}  // namespace rulelab::mpi
