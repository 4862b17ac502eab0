#include "engine/core/module.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>

namespace rulelab {
namespace {

std::mutex g_mutex;
std::map<std::string, void*> g_open;  // path -> dlopen handle; guarded by g_mutex

Result<void*> Open(const ModuleSpec& spec) {
  RULELAB_ASSIGN_OR_RETURN(const std::string path, ModulePath(spec));
  std::lock_guard lock(g_mutex);
  if (auto it = g_open.find(path); it != g_open.end()) return it->second;
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (handle == nullptr) {
    const char* why = dlerror();
    return Error::Io(std::string("the ") + spec.what + " module '" + path + "' cannot be loaded (" +
                     (why ? why : "no reason given") + "); build it with the program (target " + spec.target +
                     ") or name it in " + spec.environment_variable);
  }
  auto build = reinterpret_cast<decltype(&rulelab_module_build)>(dlsym(handle, "rulelab_module_build"));
  if (build == nullptr)
    return Error::Internal("'" + path + "' is not a rulelab module (it has no rulelab_module_build)");
  if (std::strcmp(build(), ModuleBuild()) != 0)
    return Error::Internal(std::string("the ") + spec.what + " module '" + path + "' is from another build ('" +
                           build() + "'; this program is '" + ModuleBuild() + "')");
  g_open.emplace(path, handle);
  return handle;
}

}  // namespace

const char* ModuleBuild() { return RULELAB_MODULE_BUILD; }

Result<std::string> ModulePath(const ModuleSpec& spec) {
  const char* named = std::getenv(spec.environment_variable);
  if (named != nullptr && *named != '\0') return std::string(named);
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0)
    return Error::Io(std::string("cannot find the running program (/proc/self/exe: ") + std::strerror(errno) +
                     ") to find the " + spec.what + " module next to it; name it in " + spec.environment_variable);
  std::string path(exe, size_t(n));
  path.resize(path.rfind('/') + 1);  // the kernel gives an absolute path
  return path + spec.file;
}

Result<void*> ModuleEntryPoint(const ModuleSpec& spec, const char* symbol) {
  RULELAB_ASSIGN_OR_RETURN(void* handle, Open(spec));
  void* entry = dlsym(handle, symbol);
  if (entry == nullptr)
    return Error::Internal(std::string("the ") + spec.what + " module has no entry point " + symbol);
  return entry;
}

}  // namespace rulelab
