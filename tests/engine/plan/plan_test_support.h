// Shared by the planning tests: the two reference problems loaded from data/, and helpers to
// parse actions and to sample experiences from the slippery rules world.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/formats/prada_text.h"
#include "engine/plan/task.h"
#include "engine/world/rules_world.h"
#include "test_support.h"

namespace rulelab::plan::testing {

using rulelab::testing::DataPath;

// A vocabulary, a rule set and a state (the first state line of a file).
struct Problem {
  std::shared_ptr<const Vocabulary> vocabulary;
  RuleSet rules;
  State state;
  const Vocabulary& v() const { return *vocabulary; }
};

inline State FirstState(const Vocabulary& v, const std::string& path) {
  auto text = prada::ReadFile(path);
  EXPECT_TRUE(text.ok()) << path;
  if (!text.ok()) return {};
  for (std::string_view line : prada::SplitLines(text.value())) {
    if (line.empty() || line[0] == '#') continue;
    auto s = prada::ParseStateLine(v, line, path);
    EXPECT_TRUE(s.ok()) << s.error().message();
    return s.ok() ? s.value().state : State{};
  }
  ADD_FAILURE() << path << ": no state line";
  return {};
}

// libPRADA's planning demo: data/libprada/desktop/plan_rules.dat + plan_state.dat.
inline Problem LibpradaDemo() {
  Problem p;
  auto v = prada::ReadSymbols(DataPath("desktop/symbols.dat"));
  EXPECT_TRUE(v.ok());
  p.vocabulary = std::make_shared<const Vocabulary>(std::move(v).value());
  auto r = prada::ReadRules(p.v(), DataPath("desktop/plan_rules.dat"));
  EXPECT_TRUE(r.ok()) << r.error().message();
  p.rules = std::move(r).value();
  p.state = FirstState(p.v(), DataPath("desktop/plan_state.dat"));
  return p;
}

// The slippery gripper (data/worlds/slippery): its true rules and its 6-block initial state.
inline RulesWorldDescription SlipperyWorld() {
  const std::string dir = std::string(RULELAB_SOURCE_DIR) + "/data/worlds/slippery/";
  auto d = LoadRulesWorld(dir + "symbols.dat", dir + "rules.dat", dir + "state.dat");
  EXPECT_TRUE(d.ok()) << d.error().message();
  return d.ok() ? std::move(d).value() : RulesWorldDescription{};
}
inline Problem Slippery() {
  RulesWorldDescription d = SlipperyWorld();
  return {d.vocabulary, d.rules, d.initial};
}

// Random experiences of the slippery world in episodes of 50 actions (as the learner tests).
inline std::vector<Experience> SlipperyExperiences(int steps, uint64_t seed) {
  RulesWorld world(SlipperyWorld());
  Rng rng(seed);
  std::vector<Experience> out;
  for (int t = 0; t < steps; ++t) {
    if (t % 50 == 0) world.Reset();
    auto e = world.Step(world.RandomAction(rng), rng);
    EXPECT_TRUE(e.ok());
    if (e.ok()) out.push_back(e.value());
  }
  return out;
}

inline GroundAtom Action(const Vocabulary& v, const std::string& text) {
  auto a = prada::ParseAction(v, text, "test");
  EXPECT_TRUE(a.ok()) << a.error().message();
  return a.ok() ? a.value() : GroundAtom{};
}

inline std::vector<GroundAtom> Actions(const Vocabulary& v, std::initializer_list<const char*> texts) {
  std::vector<GroundAtom> out;
  for (const char* t : texts) out.push_back(Action(v, t));
  return out;
}

inline Task Goal(const Vocabulary& v, const State& s, const std::string& goal) {
  auto t = ParseGoalTask(v, s, goal);
  EXPECT_TRUE(t.ok()) << t.error().message();
  return t.ok() ? t.value() : Task{};
}

}  // namespace rulelab::plan::testing
