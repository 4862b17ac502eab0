// The PPDDL import: each world's model, and the imported rules' predictions against a direct
// reading of PPDDL (ppddl_reference.h) on reachable and on arbitrary states, where they must
// agree exactly (variational distance 0).
#include <gtest/gtest.h>

#include <tuple>

#include "engine/formats/ppddl_check.h"
#include "engine/formats/ppddl_model.h"
#include "engine/formats/ppddl_parser.h"
#include "engine/formats/prada_symbols.h"
#include "engine/formats/prada_text.h"
#include "engine/formats/ppddl_reference.h"
#include "engine/world/rules_world.h"
#include "test_support.h"

namespace rulelab::ppddl {
namespace {

using testing::ModelStates;
using testing::NamedState;
using testing::PpddlReference;

std::string WorldFile(const std::string& world, const std::string& file) {
  return std::string(RULELAB_SOURCE_DIR) + "/data/worlds/" + world + "/" + file;
}

struct Loaded {
  Document domain_doc, problem_doc;
  Model model;
  const Domain& domain() const { return domain_doc.domains.at(0); }
  const Problem& problem() const { return problem_doc.problems.at(0); }
};

Result<Loaded> LoadTexts(const std::string& domain, const std::string& problem) {
  Loaded l;
  RULELAB_ASSIGN_OR_RETURN(l.domain_doc, ParseDocument(domain, "d.pddl"));
  RULELAB_ASSIGN_OR_RETURN(l.problem_doc, ParseDocument(problem, "p.pddl"));
  RULELAB_ASSIGN_OR_RETURN(l.model, Import(l.domain(), l.problem()));
  return l;
}

Result<Loaded> LoadWorld(const std::string& world, const std::string& problem) {
  Loaded l;
  RULELAB_ASSIGN_OR_RETURN(l.domain_doc, ReadDocument(WorldFile(world, "domain.pddl")));
  RULELAB_ASSIGN_OR_RETURN(l.problem_doc, ReadDocument(WorldFile(world, problem)));
  RULELAB_ASSIGN_OR_RETURN(l.model, Import(l.domain(), l.problem()));
  return l;
}

// The rules of `m` written one per line as "action : context -> outcome | outcome ...".
std::string RulesText(const Model& m) { return FormatRuleSet(*m.vocabulary, m.rules); }

// Compares the model with the reference on `pairs` (state, action) pairs: states from random
// walks (reset every 30 steps) when `arbitrary` is false, random subsets of all atoms when
// true; actions uniform over the schemas, arguments uniform over all objects (so many do not
// fit their types), except that a walk takes an applicable action four times in five when
// there is one. Returns how many of the actions were applicable.
int ExpectAgreement(const Loaded& l, int pairs, bool arbitrary, uint64_t seed) {
  const ppddl::Signature sig = CheckProblem(l.domain(), l.problem()).value();
  PpddlReference ref(l.domain(), l.problem(), sig);
  ModelStates states(l.model);
  Rng rng(seed);
  const auto& objects = ref.Objects();
  const auto& actions = l.domain().actions;
  std::vector<std::string> all_atoms;  // every atom over every object, for arbitrary states
  for (const auto& p : l.domain().predicates) {
    const size_t n = p.parameters.size();
    std::vector<size_t> idx(n, 0);
    while (true) {
      std::string a = Lower(p.name);
      for (size_t i : idx) a += " " + objects[i];
      all_atoms.push_back(a);
      size_t k = 0;
      while (k < n && ++idx[k] == objects.size()) idx[k++] = 0;
      if (k == n) break;
    }
  }
  NamedState s = ref.Initial();
  int applicable = 0;
  for (int t = 0; t < pairs; ++t) {
    if (arbitrary) {
      s.clear();
      for (const auto& a : all_atoms) {
        if (rng.Bernoulli(0.3)) s.insert(a);
      }
    } else if (t % 30 == 0) {
      s = ref.Initial();
    }
    auto draw = [&]() {
      const Action* a = &actions[rng.Below(actions.size())];
      std::vector<std::string> args;
      for (size_t i = 0; i < a->parameters.size(); ++i) args.push_back(objects[rng.Below(objects.size())]);
      return std::make_pair(a, args);
    };
    auto [chosen, args] = draw();
    if (!arbitrary && rng.Bernoulli(0.8)) {
      for (int tries = 0; tries < 200 && !ref.Applicable(*chosen, args, s); ++tries) std::tie(chosen, args) = draw();
    }
    const Action& action = *chosen;
    const auto truth = ref.Successors(action, args, s);
    applicable += ref.Applicable(action, args, s);
    auto predicted = Predict(*l.model.vocabulary, l.model.rules, states.ToState(s), states.Action(action.name, args));
    EXPECT_TRUE(predicted.ok());
    if (!predicted.ok()) return applicable;
    const double vd = states.Distance(predicted.value(), truth);
    EXPECT_LT(vd, 1e-12) << action.name << " in state #" << t;
    if (vd >= 1e-12) return applicable;
    if (!arbitrary) {  // walk on: sample the successor from the reference's distribution
      double u = rng.Uniform(), acc = 0;
      for (const auto& [next, p] : truth) {
        acc += p;
        if (u < acc) {
          s = next;
          break;
        }
      }
    }
  }
  return applicable;
}

TEST(PpddlImport, ExplodingBlocksworld) {
  ASSERT_OK_AND_ASSIGN(Loaded l, LoadWorld("exploding-blocksworld", "p01.pddl"));
  const Model& m = l.model;
  const Vocabulary& v = *m.vocabulary;
  EXPECT_EQ(v.ActionSymbols().size(), 4u);
  // pick-up, pick-up-from-table, and put-down and put-on-block split on whether the block
  // has detonated before.
  EXPECT_EQ(m.rules.rules.size(), 6u) << RulesText(m);
  EXPECT_EQ(m.rules.default_noise_probability, 0);
  for (const Rule& r : m.rules.rules) EXPECT_EQ(r.noise_probability, 0);
  EXPECT_NE(RulesText(m).find("put-down(X) : holding(X) block(X) -detonated(X) -table-destroyed()\n"
                              "    0.600  on-table(X) clear(X) hand-empty() -holding(X)\n"
                              "    0.400  on-table(X) clear(X) hand-empty() detonated(X) table-destroyed() -holding(X)\n"),
            std::string::npos)
      << RulesText(m);
  EXPECT_EQ(ToString(v, m.goal), "on(2 3) on(1 2)");
  ASSERT_TRUE(m.goal_reward.has_value());
  EXPECT_EQ(*m.goal_reward, 1);
  EXPECT_EQ(m.ObjectName(1), "b1");
  // block and equal are static.
  EXPECT_EQ(m.static_symbols.size(), 2u);
  EXPECT_TRUE(m.initial.Holds(GroundAtom(*v.Find("equal"), {2, 2})));
  EXPECT_TRUE(m.initial.Holds(GroundAtom(*v.Find("block"), {3})));
}

TEST(PpddlImport, TriangleTireworld) {
  ASSERT_OK_AND_ASSIGN(Loaded l, LoadWorld("triangle-tireworld", "p01.pddl"));
  const Model& m = l.model;
  EXPECT_EQ(m.rules.rules.size(), 3u) << RulesText(m);
  EXPECT_NE(RulesText(m).find("move-car(X Y) : vehicle-at(X) road(X Y) location(Y) location(X) -flat-tire() -equal(X Y)\n"
                              "    0.500  vehicle-at(Y) -vehicle-at(X)\n"
                              "    0.500  vehicle-at(Y) flat-tire() -vehicle-at(X)\n"),
            std::string::npos)
      << RulesText(m);
  EXPECT_EQ(m.initial.objects().size(), 6u);
  EXPECT_EQ(ToString(*m.vocabulary, m.goal), "vehicle-at(3)");
}

TEST(PpddlImport, SlipperyGripper) {
  ASSERT_OK_AND_ASSIGN(Loaded l, LoadWorld("slippery-gripper", "p01.pddl"));
  const Model& m = l.model;
  const Vocabulary& v = *m.vocabulary;
  // "nothing on ?b and nothing held" became two derived symbols over block(Y).
  EXPECT_EQ(prada::WriteDefinition(v, v.at(*v.Find("exists-1"))), "E Y block(Y) on(Y X)");
  EXPECT_EQ(prada::WriteDefinition(v, v.at(*v.Find("exists-2"))), "E X block(X) holding(X)");
  // pick-up with a wet gripper from the table: "drops it on the table" leaves it where it
  // was (PPDDL deletes before it adds), so that rule has its own outcome.
  EXPECT_NE(RulesText(m).find("pick-up(X Y) : on(X Y) wet() block(X) equal(1 Y) -equal(X Y) -exists-1(X) -exists-2()\n"
                              "    0.300  <no-change>\n"
                              "    0.300  on(X 1)\n"
                              "    0.400  holding(X) -on(X Y)\n"),
            std::string::npos)
      << RulesText(m);
  EXPECT_EQ(m.ObjectName(1), "table");
}

TEST(PpddlImport, EveryProblemOfEveryWorldImports) {
  for (const std::string world : {"exploding-blocksworld", "triangle-tireworld", "slippery-gripper"}) {
    for (int k = 1;; ++k) {
      const std::string file = (k < 10 ? "p0" : "p") + std::to_string(k) + ".pddl";
      if (!prada::ReadFile(WorldFile(world, file)).ok()) {
        EXPECT_GE(k, 4) << world << " has fewer than three problems";
        break;
      }
      auto m = LoadModel(WorldFile(world, "domain.pddl"), WorldFile(world, file));
      ASSERT_TRUE(m.ok()) << world << "/" << file << ": " << m.error().message();
      EXPECT_FALSE(m->goal.empty());
      EXPECT_FALSE(m->rules.rules.empty());
    }
  }
}

TEST(PpddlImport, AgreesWithPpddlOnTheWorlds) {
  for (const std::string world : {"exploding-blocksworld", "triangle-tireworld", "slippery-gripper"}) {
    for (const std::string problem : {"p01.pddl", "p02.pddl"}) {
      SCOPED_TRACE(world + "/" + problem);
      ASSERT_OK_AND_ASSIGN(Loaded l, LoadWorld(world, problem));
      const int walk = ExpectAgreement(l, 400, false, 7);
      const int arbitrary = ExpectAgreement(l, 400, true, 8);
      // The comparison means something only if actions do apply.
      EXPECT_GT(walk, 20);
      EXPECT_GT(arbitrary, 5);
    }
  }
}

// A domain written to exercise what the worlds do not: forall effects, nested conditional
// and probabilistic effects, adds and deletes that may meet, or/imply/exists, either types,
// constants inside quantifiers.
constexpr const char* kTricky = R"((define (domain tricky)
  (:requirements :typing :adl :probabilistic-effects)
  (:types red blue - thing)
  (:constants k - red)
  (:predicates (p ?x ?y - thing) (q ?x - thing) (flag))
  (:action swap :parameters (?x ?y - thing)
    :precondition (or (q ?x) (exists (?z - blue) (p ?z k)))
    :effect (and (p ?x ?y) (not (p ?y ?x))
                 (probabilistic 0.5 (when (flag) (probabilistic 0.5 (not (flag)) 0.25 (q ?y)))
                                0.3 (forall (?z - (either red blue)) (when (p ?z ?x) (q ?z))))))
  (:action sweep :parameters (?x - red)
    :precondition (forall (?z - thing) (imply (q ?z) (p ?z ?x)))
    :effect (forall (?z - blue) (probabilistic 0.5 (not (q ?z))))))
)";

constexpr const char* kTrickyProblem = R"((define (problem t1) (:domain tricky)
  (:objects r1 - red b1 b2 - blue)
  (:init (q r1) (p b1 k) (flag)))
)";

TEST(PpddlImport, AgreesWithPpddlOnForallAndNestedEffects) {
  ASSERT_OK_AND_ASSIGN(Loaded l, LoadTexts(kTricky, kTrickyProblem));
  EXPECT_GT(ExpectAgreement(l, 600, true, 3), 50);
  EXPECT_GT(ExpectAgreement(l, 600, false, 4), 50);
  // sweep: each blue block independently: 2 blocks, 4 outcomes of probability 1/4.
  for (const Rule& r : l.model.rules.rules) {
    if (l.model.vocabulary->at(r.action.symbol).name != "sweep") continue;
    ASSERT_EQ(r.outcomes.size(), 4u) << FormatRule(*l.model.vocabulary, r);
    for (const Outcome& o : r.outcomes) EXPECT_DOUBLE_EQ(o.probability, 0.25);
  }
}

TEST(PpddlImport, AnAddAndADeleteThatMeetKeepTheAtom) {
  ASSERT_OK_AND_ASSIGN(Loaded l, LoadTexts("(define (domain m) (:predicates (p ?x))\n"
                                           "  (:action a :parameters (?x ?y) :effect (and (p ?x) (not (p ?y)))))",
                                           "(define (problem m1) (:domain m) (:objects u w))"));
  // Two rules: ?x = ?y (p stays true) and ?x ≠ ?y.
  EXPECT_EQ(FormatRuleSet(*l.model.vocabulary, l.model.rules),
            "a(X Y) : equal(X Y)\n    1.000  p(X)\n    0.000  <noise>\n\n"
            "a(X Y) : -equal(X Y)\n    1.000  p(X) -p(Y)\n    0.000  <noise>\n\n"
            "default : --\n    1.000  <no-change>\n    0.000  <noise>\n");
  EXPECT_GT(ExpectAgreement(l, 100, true, 5), 50);
}

TEST(PpddlImport, TheRulesWorldSimulatesTheDomain) {
  // The model drives a RulesWorld: from the initial state an inapplicable action changes
  // nothing and no noise is ever applied.
  ASSERT_OK_AND_ASSIGN(Loaded l, LoadWorld("triangle-tireworld", "p01.pddl"));
  RulesWorldDescription d{l.model.vocabulary, l.model.rules, l.model.initial, NoiseModel::kNoChange};
  RulesWorld world(d);
  Rng rng(1);
  const Vocabulary& v = *l.model.vocabulary;
  GroundAtom change(*v.Find("change-tire"), {});
  ASSERT_OK_AND_ASSIGN(Experience e, world.Step(change, rng));
  EXPECT_EQ(e.post, e.pre);
  GroundAtom move(*v.Find("move-car"), {1, 2});
  ASSERT_OK_AND_ASSIGN(Experience f, world.Step(move, rng));
  EXPECT_TRUE(f.post.Holds(GroundAtom(*v.Find("vehicle-at"), {2})));
  EXPECT_FALSE(f.post.Holds(GroundAtom(*v.Find("vehicle-at"), {1})));
}

TEST(PpddlImport, ObjectsNamedONKeepTheirIds) {
  ASSERT_OK_AND_ASSIGN(Loaded l, LoadTexts("(define (domain m) (:predicates (p ?x)))",
                                           "(define (problem m1) (:domain m) (:objects o10 o7) (:init (p o7)))"));
  EXPECT_EQ(l.model.initial.objects(), (std::vector<ObjectId>{7, 10}));
  ASSERT_OK_AND_ASSIGN(Loaded mixed, LoadTexts("(define (domain m) (:predicates (p ?x)))",
                                               "(define (problem m1) (:domain m) (:objects o10 x) (:init (p x)))"));
  EXPECT_EQ(mixed.model.initial.objects(), (std::vector<ObjectId>{1, 2}));
}

TEST(PpddlImport, RefusesWhatItCannotMultiplyOut) {
  // 20 independent conditional effects: 2^20 combinations, more than the limit.
  std::string objects;
  for (int i = 0; i < 20; ++i) objects += " x" + std::to_string(i);
  ASSERT_OK_AND_ASSIGN(Document d, ParseDocument("(define (domain m) (:predicates (p ?x) (q ?x))\n"
                                                 "  (:action a :effect (forall (?z) (when (p ?z) (q ?z)))))",
                                                 "d.pddl"));
  ASSERT_OK_AND_ASSIGN(Document p, ParseDocument("(define (problem m1) (:domain m) (:objects" + objects + "))", "p"));
  ImportLimits limits;
  limits.max_combinations = 1000;
  auto m = Import(d.domains[0], p.problems[0], limits);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().message(),
            "d.pddl:2:12: action 'a': more than 1000 combinations of conditional effects to multiply out");
  auto wide = LoadTexts("(define (domain m) (:predicates (p ?a ?b ?c ?d ?e)))", "(define (problem m1) (:domain m))");
  ASSERT_FALSE(wide.ok());
  EXPECT_EQ(wide.error().message(),
            "d.pddl:1:34: predicate 'p' has 5 parameters; rulelab's symbols take at most 4");
}

TEST(PpddlImport, LoadModelNamesTheFiles) {
  auto m = LoadModel(WorldFile("triangle-tireworld", "domain.pddl"), WorldFile("triangle-tireworld", "nowhere.pddl"));
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message().find("nowhere.pddl"), std::string::npos) << m.error().message();
  auto both = LoadModel(WorldFile("triangle-tireworld", "domain.pddl"), "");
  ASSERT_FALSE(both.ok());
  EXPECT_NE(both.error().message().find("holds 0 problems"), std::string::npos) << both.error().message();
}

}  // namespace
}  // namespace rulelab::ppddl
