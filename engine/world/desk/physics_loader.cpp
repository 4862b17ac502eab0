// Where PhysicsScene::Create finds its implementation (engine/world/desk/physics.h): linked
// into the program, or in the physics module.
#include <atomic>
#include <cstdio>
#include <cstdlib>

#include "engine/world/desk/physics.h"

// Weak: null unless physics.cpp is linked into this program (as an object library, so that the
// linker does not leave it out for want of a strong reference).
extern "C" __attribute__((weak)) rulelab::desk::PhysicsScene* rulelab_desk_physics_create(
    const rulelab::desk::ScenarioDescription* d, const rulelab::desk::DeskConfiguration* c);

namespace rulelab::desk {
namespace {

using Factory = decltype(&rulelab_desk_physics_create);
std::atomic<Factory> g_factory{nullptr};

}  // namespace

Status LoadPhysics() {
  if (g_factory.load(std::memory_order_acquire) != nullptr) return Status::Ok();
  if (&rulelab_desk_physics_create != nullptr) {
    g_factory.store(&rulelab_desk_physics_create, std::memory_order_release);
    return Status::Ok();
  }
  RULELAB_ASSIGN_OR_RETURN(void* entry, ModuleEntryPoint(kPhysicsModule, "rulelab_desk_physics_create"));
  g_factory.store(reinterpret_cast<Factory>(entry), std::memory_order_release);
  return Status::Ok();
}

std::unique_ptr<PhysicsScene> PhysicsScene::Create(const ScenarioDescription& d, const DeskConfiguration& c) {
  if (g_factory.load(std::memory_order_acquire) == nullptr) {
    // A broken REQUIRES (DeskWorld::Create loads the physics): no result to return it in.
    if (Status s = LoadPhysics(); !s.ok()) {
      std::fprintf(stderr, "rulelab: %s\n", s.error().message().c_str());
      std::abort();
    }
  }
  return std::unique_ptr<PhysicsScene>(g_factory.load(std::memory_order_acquire)(&d, &c));
}

}  // namespace rulelab::desk
