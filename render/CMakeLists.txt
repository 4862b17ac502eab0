# render/: the off-screen renderer of the world's plain-data scene (engine/world/scene.h) to PNG.
# The only folder that uses OpenGL. Three targets (docs/architecture.md):
#  - rulelab_render_api: what the programs that ask for pictures link (options and their
#    validation, the camera presets, the RendererPool interface, the module loader): no GL, no
#    libpng, no Eigen;
#  - rulelab_render: the renderer itself with OSMesa and libpng, linked directly only by the
#    renderer's tests and benchmark;
#  - rulelab_render_module: rulelab_render as the shared object cli/librulelab_render.so that
#    rulelab_render_api opens at first use (render/module.h).
# OSMesa is linked through pkg-config alone: adding OpenGL::GL or -lGL as well routes the gl*
# calls to GLVND and frames come out black (docs/renderer.md).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)

add_library(rulelab_render_api STATIC camera.cpp options.cpp module.cpp)
rulelab_layer(rulelab_render_api USES rulelab_core rulelab_world)

add_library(rulelab_render STATIC camera_math.cpp png.cpp renderer.cpp renderer_pool.cpp shaders.cpp)
rulelab_layer(rulelab_render
  USES rulelab_render_api rulelab_core rulelab_world Threads::Threads
  PRIVATE Eigen3::Eigen PkgConfig::OSMESA PNG::PNG)

rulelab_module(rulelab_render_module FILE rulelab_render SOURCES module_entry.cpp LINKS rulelab_render)
