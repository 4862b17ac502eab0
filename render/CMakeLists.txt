# render/: the off-screen renderer of the world's plain-data scene (engine/world/scene.h) to PNG.
# The only folder that uses OpenGL. OSMesa is linked through pkg-config alone: adding
# OpenGL::GL or -lGL as well routes the gl* calls to GLVND and frames come out black
# (../shared/STACK.md).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)

add_library(rulelab_render
  camera.cpp
  png.cpp
  renderer.cpp
  renderer_pool.cpp
  shaders.cpp
)
target_include_directories(rulelab_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rulelab_render
  PUBLIC rulelab_engine Threads::Threads
  PRIVATE PkgConfig::OSMESA PNG::PNG)
