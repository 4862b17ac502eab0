// MPI as a module (engine/core/module.h): `rulelab sweep` under mpirun opens librulelab_mpi.so,
// which links Open MPI, so that the rulelab program links no MPI library and runs where none is
// installed. What crosses the boundary is a table of C functions over byte buffers: the little
// that a sweep's scheduler needs (engine/experiment/sweep_scheduler.h).
//
// The module is built only when CMake finds MPI (find_package(MPI), the top-level
// CMakeLists.txt says which); without it `rulelab sweep` runs on one machine.
#pragma once

#include <cstddef>

#include "engine/core/module.h"

namespace rulelab::mpi {

inline constexpr ModuleSpec kMpiModule{"MPI", "librulelab_mpi.so", "RULELAB_MPI_MODULE", "rulelab_mpi_module"};

}  // namespace rulelab::mpi

extern "C" {

// Every function returns 0 on success and otherwise writes why into the module's last error
// (error()). Not thread-safe: one thread of the process calls them (MPI_THREAD_FUNNELED).
struct RulelabMpiFunctions {
  // MPI_Init_thread (funneled) and the rank and size of MPI_COMM_WORLD.
  int (*init)(int* rank, int* size);
  int (*send)(int to, int tag, const char* bytes, size_t size);
  // Whether a message has arrived (MPI_Iprobe, any source and tag): 1 with its source, tag and
  // size, 0 without, -1 on an error.
  int (*probe)(int* from, int* tag, size_t* size);
  // Receives the message probe() announced (from, tag, size as it said).
  int (*receive)(int from, int tag, char* buffer, size_t size);
  // MPI_Abort of the whole job with `code`; does not return.
  void (*abort)(int code);
  int (*finalize)(void);
  const char* (*error)(void);  // the last failure's message
};

// The module's entry point besides rulelab_module_build: its functions (static storage).
const RulelabMpiFunctions* rulelab_mpi_module_functions(void);
}
