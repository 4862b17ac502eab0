# The Bullet desk world (issue 5): a library of its own, so that only what uses the desk world
# links Bullet. Bullet comes through pkg-config: Debian's BulletConfig.cmake is broken (STACK.md).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
add_library(rulelab_desk
  scenario.cpp
  configuration.cpp
  physics_loader.cpp
  perception.cpp
  desk_scene.cpp
  desk_world.cpp
)
rulelab_layer(rulelab_desk USES rulelab_world)
# Bullet itself, behind PhysicsScene (physics.h): linked into the desk world's tests and
# benchmark as this object library, and into the module the rulelab program opens when it makes
# a desk world, so that its other commands start without Bullet.
add_library(rulelab_desk_physics OBJECT physics.cpp)
set_target_properties(rulelab_desk_physics PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
rulelab_layer(rulelab_desk_physics USES rulelab_desk PkgConfig::BULLET)
rulelab_module(rulelab_desk_physics_module FILE rulelab_desk_physics SOURCES physics_module_entry.cpp
               LINKS rulelab_desk_physics)
