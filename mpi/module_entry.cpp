// The MPI module (mpi/module.h): Open MPI behind a table of C functions.
// The C API only: Open MPI's C++ bindings would need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <climits>
#include <cstdlib>
#include <string>

#include "mpi/module.h"

#define RULELAB_MODULE_EXPORT extern "C" __attribute__((visibility("default")))

namespace {

std::string last_error;

int Failed(const char* what, int code) {
  char text[MPI_MAX_ERROR_STRING] = "";
  int length = 0;
  MPI_Error_string(code, text, &length);
  last_error = std::string(what) + ": " + text;
  return -1;
}

int Init(int* rank, int* size) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {
    // Every rank of a sweep that waits sleeps between polls itself (mpi/messenger.h). Open MPI
    // oversubscribed (more ranks than cores, or --oversubscribe) instead yields the core in
    // every poll, which under load cost ~20 ms a pair (docs/benchmarks.md); unless the user
    // says otherwise, it does not.
    setenv("OMPI_MCA_mpi_yield_when_idle", "0", 0);
    int provided = 0;
    if (int e = MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided); e != MPI_SUCCESS) {
      return Failed("MPI_Init_thread", e);
    }
  }
  // Errors come back as codes, not as the job's abort, so that the program can say which call failed.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  if (int e = MPI_Comm_rank(MPI_COMM_WORLD, rank); e != MPI_SUCCESS) return Failed("MPI_Comm_rank", e);
  if (int e = MPI_Comm_size(MPI_COMM_WORLD, size); e != MPI_SUCCESS) return Failed("MPI_Comm_size", e);
  return 0;
}

int Send(int to, int tag, const char* bytes, size_t size) {
  if (size > static_cast<size_t>(INT_MAX)) {
    last_error = "a message of " + std::to_string(size) + " bytes is more than MPI can send at once";
    return -1;
  }
  if (int e = MPI_Send(bytes, static_cast<int>(size), MPI_BYTE, to, tag, MPI_COMM_WORLD); e != MPI_SUCCESS) {
    return Failed("MPI_Send", e);
  }
  return 0;
}

int Probe(int* from, int* tag, size_t* size) {
  int flag = 0;
  MPI_Status status;
  if (int e = MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status); e != MPI_SUCCESS) {
    return Failed("MPI_Iprobe", e);
  }
  if (!flag) return 0;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  *from = status.MPI_SOURCE;
  *tag = status.MPI_TAG;
  *size = static_cast<size_t>(count);
  return 1;
}

int Receive(int from, int tag, char* buffer, size_t size) {
  if (int e = MPI_Recv(buffer, static_cast<int>(size), MPI_BYTE, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      e != MPI_SUCCESS) {
    return Failed("MPI_Recv", e);
  }
  return 0;
}

void Abort(int code) { MPI_Abort(MPI_COMM_WORLD, code); }

int Finalize() {
  if (int e = MPI_Finalize(); e != MPI_SUCCESS) return Failed("MPI_Finalize", e);
  return 0;
}

const char* LastError() { return last_error.c_str(); }

const RulelabMpiFunctions kFunctions{Init, Send, Probe, Receive, Abort, Finalize, LastError};

}  // namespace

RULELAB_MODULE_EXPORT const char* rulelab_module_build() { return RULELAB_MODULE_BUILD; }

RULELAB_MODULE_EXPORT const RulelabMpiFunctions* rulelab_mpi_module_functions() { return &kFunctions; }
