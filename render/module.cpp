#include "render/module.h"

namespace rulelab::render {

Result<std::unique_ptr<RendererPool>> LoadRendererPool(int size, int nice) {
  RULELAB_ASSIGN_OR_RETURN(void* entry, ModuleEntryPoint(kRendererModule, "rulelab_render_module_create_pool"));
  Result<std::unique_ptr<RendererPool>> pool = Error::Internal("the renderer module made no pool");
  reinterpret_cast<decltype(&rulelab_render_module_create_pool)>(entry)(size, nice, &pool);
  return pool;
}

}  // namespace rulelab::render
