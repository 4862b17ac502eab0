# The Bullet desk world (issue 5): a library of its own, so that only what uses the desk world
# links Bullet. Bullet comes through pkg-config: Debian's BulletConfig.cmake is broken (STACK.md).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
add_library(rulelab_desk
  scenario.cpp
  configuration.cpp
  physics.cpp
  perception.cpp
  desk_scene.cpp
  desk_world.cpp
)
rulelab_layer(rulelab_desk USES rulelab_world PRIVATE PkgConfig::BULLET)
