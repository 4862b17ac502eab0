// The renderer module's entry points (render/module.h). The module is compiled with hidden
// visibility and links its static libraries with --exclude-libs, so these are all it exports.
#include "render/module.h"

#define RULELAB_MODULE_EXPORT extern "C" __attribute__((visibility("default")))

RULELAB_MODULE_EXPORT const char* rulelab_module_build() { return RULELAB_MODULE_BUILD; }

RULELAB_MODULE_EXPORT void rulelab_render_module_create_pool(
    int size, int nice, rulelab::Result<std::unique_ptr<rulelab::render::RendererPool>>* out) {
  *out = rulelab::render::RendererPool::Create(size, nice);
}
