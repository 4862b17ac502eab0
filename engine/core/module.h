// Modules: parts of rulelab built as shared objects of their own and opened with dlopen by the
// commands that use them, so that every other command starts without their libraries. (OSMesa
// brings LLVM, z3, ICU and thirty more libraries: ~70 ms and ~60 MB at start; cpp-httplib
// brings OpenSSL and brotli. Figures: docs/benchmarks.md, "Whole-process figures".)
//
// The modules are the renderer (render/module.h) and the server (server/module.h). Each is
// found next to the running program, or where an environment variable says, and exports C
// entry points, among them rulelab_module_build(), its build stamp. What crosses the boundary
// beyond that is C++ (interfaces with virtual functions, rulelab's value types): sound because a
// module is built with the program, from the same sources, by the same compiler, against the
// same libstdc++; the stamp (project version, build type, compiler) catches a module from
// another build, which is refused, never called.
#pragma once

#include <string>

#include "engine/core/result.h"

namespace rulelab {

struct ModuleSpec {
  const char* what;                  // for messages: "renderer", "server"
  const char* file;                  // the file name next to the program, e.g. "librulelab_render.so"
  const char* environment_variable;  // names another path to load instead, e.g. "RULELAB_RENDER_MODULE"
  const char* target;                // the CMake target that builds it, for messages
};

// The build stamp of this build (RULELAB_MODULE_BUILD, cmake/modules.cmake).
const char* ModuleBuild();

// Where the module is looked for: the path in spec.environment_variable when that is set and
// not empty, else spec.file in the directory of the running program (/proc/self/exe). Fails
// with Io when /proc/self/exe cannot be read.
Result<std::string> ModulePath(const ModuleSpec& spec);

// The address of entry point `symbol` of the module, opening the module first if this process
// has not. A module once opened stays loaded until the process ends (RTLD_NODELETE): libraries
// such as OSMesa cannot be unloaded safely, and LeakSanitizer must still see their frames at
// exit. Its symbols stay out of the program's namespace (RTLD_LOCAL).
// Fails with Io, naming the path and the loader's reason, when the module is missing or cannot
// be loaded; with Internal when it is from another build (its stamp differs from ModuleBuild())
// or lacks the entry point. A failed open is tried again by the next call. Thread-safe.
Result<void*> ModuleEntryPoint(const ModuleSpec& spec, const char* symbol);

}  // namespace rulelab

// Every module defines this (C linkage): its build stamp, RULELAB_MODULE_BUILD as it was built.
extern "C" const char* rulelab_module_build();
