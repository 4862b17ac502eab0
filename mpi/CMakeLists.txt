# mpi/: MPI for `rulelab sweep` (docs/sweeps.md).
#  - rulelab_mpi_api: the Messenger over the module (messenger.h); links no MPI, so the rulelab
#    program links it.
#  - rulelab_mpi_module: Open MPI behind C functions, the shared object cli/librulelab_mpi.so
#    that rulelab_mpi_api opens (module.h). Built only when CMake finds MPI.
rulelab_layer_library(rulelab_mpi_api SOURCES messenger.cpp USES rulelab_core rulelab_experiment)
find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
  message(STATUS "MPI found (${MPI_C_LIBRARIES}): building the MPI module, `rulelab sweep` runs under mpirun")
  rulelab_module(rulelab_mpi_module FILE rulelab_mpi SOURCES module_entry.cpp LINKS MPI::MPI_C)
  target_include_directories(rulelab_mpi_module PRIVATE ${PROJECT_SOURCE_DIR})
  set(RULELAB_MPIEXEC ${MPIEXEC_EXECUTABLE} CACHE INTERNAL "mpirun, for the tests")
else()
  message(STATUS "MPI not found (install libopenmpi-dev): no MPI module, `rulelab sweep` runs on one machine only")
  set(RULELAB_MPIEXEC "" CACHE INTERNAL "mpirun, for the tests")
endif()
