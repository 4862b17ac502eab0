cmake_minimum_required(VERSION 3.25)
project(rulelab VERSION 0.1.0 LANGUAGES CXX C)

# Configurations: Release (the default) and Sanitize (AddressSanitizer + UBSan, for CI).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Release, RelWithDebInfo, Debug or Sanitize" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG")
# -g1: line tables, all a sanitizer's report needs; full debug information would make the
# Sanitize build (CI builds it from scratch) a third slower and its objects twice as large.
set(CMAKE_CXX_FLAGS_SANITIZE "-O1 -g1 -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined")
set(CMAKE_EXE_LINKER_FLAGS_SANITIZE "-fsanitize=address,undefined")
set(CMAKE_SHARED_LINKER_FLAGS_SANITIZE "-fsanitize=address,undefined")
set(CMAKE_MODULE_LINKER_FLAGS_SANITIZE "-fsanitize=address,undefined")
# Position-independent code everywhere: the static libraries are linked into the modules the
# program loads at first use (the renderer, render/module.h) as well as into the program.
# Without semantic interposition, -fPIC inlines and calls as directly as -fPIE does.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)

option(RULELAB_BUILD_TESTS "Build the unit and API tests" ON)
option(RULELAB_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(RULELAB_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)

add_compile_options(-Wall -Wextra -Wno-sign-compare)

# ccache, where the machine has it, makes rebuilds in several work trees cheap; CI has none.
find_program(RULELAB_CCACHE ccache)
if(RULELAB_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${RULELAB_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${RULELAB_CCACHE})
endif()

# Dependencies: Debian 12 packages (docs/design.md §4.9, §5.4 and §6.10 say how the awkward ones are found).
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(nlohmann_json 3.11 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

include(CTest)
include(cmake/layers.cmake)
include(cmake/modules.cmake)

add_subdirectory(engine)
if(EXISTS ${PROJECT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
add_subdirectory(api)
add_subdirectory(mpi)
add_subdirectory(server)
add_subdirectory(cli)

if(RULELAB_BUILD_TESTS)
  find_package(GTest REQUIRED CONFIG)
  add_subdirectory(tests)
endif()
if(RULELAB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED CONFIG)
  add_subdirectory(bench)
endif()
if(RULELAB_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
