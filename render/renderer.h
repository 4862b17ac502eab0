// The off-screen renderer: draws a world's plain-data Scene (engine/world/scene.h) into an RGB
// image with Mesa's OSMesa (llvmpipe: OpenGL 4.5 core, no display, no GPU), and says where each
// object's label goes on that image.
//
// What a frame shows: every cuboid and sphere part in its colour, lit by one directional sun
// with shadows (shadow map, filtered) and a sky/bounce ambient term, cuboid edges darkened by
// about a pixel so stacked blocks read apart, 4x multisampled. A cuboid with role "floor" is shaded
// as ground; a scene without one gets a ground plane under its lowest part, fading into the
// background far away. Part colours are taken as display (sRGB) values, which is what
// PaletteColour returns (the published Okabe-Ito values): the top of a block in full sun shows
// the part's colour to within a few levels, so the palette's colour-blind safety carries over.
//
// Determinism: a frame is a pure function of (scene, options) on a given machine and Mesa
// build: no time, no state carried over from earlier frames; two renderers give identical bytes.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "engine/core/result.h"
#include "engine/world/scene.h"
#include "render/options.h"
#include "render/png.h"

namespace rulelab::render {

struct Frame {
  Image image;
  std::vector<LabelAnchor> anchors;  // one per Scene::objects entry, in the same order
};

// One OSMesa context with its shaders, meshes and framebuffers.
//
// Threading: not thread-safe. One thread at a time may call Render; different threads may take
// turns (RendererPool does). Render makes the context current on the calling thread and
// releases it before returning, so the thread has no current OSMesa context afterwards.
class Renderer {
 public:
  // Creates the context (OpenGL 3.3 core or later), compiles the shaders and draws a small
  // warm-up frame, because llvmpipe compiles its shader variants on first use and that first
  // frame costs several times a normal one. Fails with Unsupported when OSMesa cannot give a
  // core context, Internal when a shader or framebuffer cannot be built.
  static Result<std::unique_ptr<Renderer>> Create();

  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws `scene` as seen by options.camera. Fails with InvalidArgument when ValidateOptions or
  // ValidateScene fails (nothing is drawn), Internal on a GL error.
  Result<Frame> Render(const Scene& scene, const RenderOptions& options);

 private:
  struct Impl;
  explicit Renderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace rulelab::render
