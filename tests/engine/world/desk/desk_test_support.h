// Helpers of the desk-world tests: the desk vocabulary, scenarios built in code, and worlds.
#pragma once

#include <memory>
#include <string>

#include "engine/world/desk/builtins.h"
#include "engine/world/desk/desk_world.h"
#include "test_support.h"

namespace rulelab::desk::testing {

using rulelab::testing::Atom;

// A scenario with no objects yet, the table 60 as in the built-ins, and no motion noise.
inline ScenarioDescription EmptyScenario() {
  ScenarioDescription d;
  d.name = "test";
  d.noise.release_sd = 0;
  d.noise.grasp_sd = 0;
  return d;
}

inline void Add(ScenarioDescription& d, ObjectId id, ObjectKind kind, int size, Placement placement,
                bool closed = true) {
  DeskObject o;
  o.id = id;
  o.kind = kind;
  o.size = size;
  o.placement = placement;
  o.closed = closed;
  d.objects.push_back(o);
}

inline Placement At(double x, double y) { return {Placement::Kind::kTable, x, y, 0}; }
inline Placement On(ObjectId support) { return {Placement::Kind::kOn, 0, 0, support}; }
inline Placement In(ObjectId box) { return {Placement::Kind::kIn, 0, 0, box}; }
inline Placement Floor(double x, double y) { return {Placement::Kind::kFloor, x, y, 0}; }
inline Placement Held(double x, double y) { return {Placement::Kind::kHand, x, y, 0}; }

// REQUIRES: the description is valid (the test fails otherwise).
inline std::unique_ptr<DeskWorld> MustCreate(const ScenarioDescription& d) {
  auto w = DeskWorld::Create(d, desk::DeskVocabulary());
  EXPECT_TRUE(w.ok()) << w.error().message();
  return w.ok() ? std::move(w).value() : nullptr;
}

// A built-in scenario (builtins.h).
inline ScenarioDescription MustLoad(const std::string& name) {
  auto d = FindBuiltinScenario(name);
  EXPECT_TRUE(d.has_value()) << "no built-in scenario " << name;
  return d ? *std::move(d) : ScenarioDescription{};
}

inline GroundAtom Act(const std::string& name, ObjectId x) { return Atom(*desk::DeskVocabulary(), name, {x}); }

// The state in libPRADA's syntax, primitives only, with extra objects.
inline State Expected(const std::string& line) {
  return rulelab::testing::MustParseState(*desk::DeskVocabulary(), line);
}

}  // namespace rulelab::desk::testing
