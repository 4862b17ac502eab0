// The renderer as a module (engine/core/module.h), opened at the first picture: the programs
// that may draw (`rulelab render`, the server) link only rulelab_render_api, and the renderer
// with OSMesa and libpng is the shared object kRendererModule.file next to them. Every command
// that never draws starts without OSMesa (which alone costs ~70 ms and ~60 MB at start).
#pragma once

#include <memory>

#include "engine/core/module.h"
#include "engine/core/result.h"
#include "render/renderer_pool.h"

namespace rulelab::render {

inline constexpr ModuleSpec kRendererModule{"renderer", "librulelab_render.so", "RULELAB_RENDER_MODULE",
                                            "rulelab_render_module"};

// Opens the renderer module if this process has not, then makes a pool in it, as
// RendererPool::Create(size, nice) does. Fails as ModuleEntryPoint fails (Io when the module is
// missing: the message names the path and RULELAB_RENDER_MODULE), otherwise as
// RendererPool::Create. Thread-safe.
Result<std::unique_ptr<RendererPool>> LoadRendererPool(int size = 0, int nice = 0);

}  // namespace rulelab::render

// The module's entry point (render/module_entry.cpp), besides rulelab_module_build:
// RendererPool::Create(size, nice), written to *out. REQUIRES: out != nullptr.
extern "C" void rulelab_render_module_create_pool(int size, int nice,
                                                  rulelab::Result<std::unique_ptr<rulelab::render::RendererPool>>* out);
