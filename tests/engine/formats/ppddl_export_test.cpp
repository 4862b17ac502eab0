// The PPDDL export: data/worlds/slippery's rules → PPDDL → imported give the same predictions
// (variational distance 0 on 1,000 sampled pairs) under both noise mappings; what PPDDL 1.0
// cannot say is refused by name.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/formats/ppddl_export.h"
#include "engine/formats/ppddl_model.h"
#include "engine/formats/ppddl_parser.h"
#include "engine/formats/ppddl_writer.h"
#include "engine/logic/facts.h"
#include "engine/logic/prediction.h"
#include "engine/world/rules_world.h"
#include "test_support.h"

namespace rulelab::ppddl {
namespace {

using testing::MustParseRule;
using testing::MustParseRules;
using testing::MustParseState;
using testing::MustParseSymbols;

std::string Slippery(const std::string& file) {
  return std::string(RULELAB_SOURCE_DIR) + "/data/worlds/slippery/" + file;
}

// Exports, writes, parses and imports: what a planner elsewhere would read back.
Result<Model> ThroughPpddl(const Vocabulary& v, const RuleSet& rules, const State& state, NoiseMapping noise,
                           Exported* exported = nullptr) {
  ExportOptions options;
  options.noise = noise;
  RULELAB_ASSIGN_OR_RETURN(Exported e, ExportPpddl(v, rules, options, &state));
  RULELAB_ASSIGN_OR_RETURN(Document d, ParseDocument(WriteDomain(e.domain), "domain.pddl"));
  RULELAB_ASSIGN_OR_RETURN(Document p, ParseDocument(WriteProblem(*e.problem), "problem.pddl"));
  if (exported) *exported = e;
  return Import(d.domains.at(0), p.problems.at(0));
}

// A state of one vocabulary in another, symbols matched by name; atoms of symbols the other
// lacks are left out.
State Translate(const State& s, const Vocabulary& from, const Vocabulary& to) {
  std::vector<GroundAtom> atoms;
  for (GroundAtom g : s.atoms()) {
    auto id = to.Find(from.at(g.symbol).name);
    if (!id || !to.at(*id).is_primitive()) continue;
    g.symbol = *id;
    atoms.push_back(g);
  }
  return State(s.objects(), atoms, {});
}

// What the original model predicts, as the export says PPDDL should see it: under kNoChange
// the noise mass is no change.
Prediction Expected(Prediction p, const State& pre, NoiseMapping noise) {
  if (noise == NoiseMapping::kNoChange && p.noise > 0) {
    bool found = false;
    for (auto& [s, q] : p.successors) {
      if (s == pre) {
        q += p.noise;
        found = true;
      }
    }
    if (!found) p.successors.emplace_back(pre, p.noise);
    p.noise = 0;
  }
  return p;
}

// The mean variational distance over `pairs` sampled pairs between the original rules and
// their PPDDL form; fails the test on any pair where more than one schema instance applies.
double RoundTripDistance(NoiseMapping noise, int pairs, double* max_vd) {
  const RulesWorldDescription truth =
      LoadRulesWorld(Slippery("symbols.dat"), Slippery("rules.dat"), Slippery("state.dat")).value();
  const Vocabulary& v = *truth.vocabulary;
  Exported exported;
  auto imported = ThroughPpddl(v, truth.rules, truth.initial, noise, &exported);
  EXPECT_TRUE(imported.ok()) << (imported.ok() ? std::string() : imported.error().message());
  if (!imported.ok()) return 1;
  const Model& m = imported.value();
  const Vocabulary& w = *m.vocabulary;
  const std::optional<SymbolId> dead = w.Find(exported.dead_predicate);
  RulesWorld world(truth);
  Rng rng(2024);
  double total = 0;
  *max_vd = 0;
  int covered = 0;
  for (int t = 0; t < pairs; ++t) {
    if (t % 50 == 0) world.Reset();
    const State pre = world.state();
    const GroundAtom action = world.RandomAction(rng);
    const Prediction p = Expected(Predict(v, truth.rules, pre, action).value(), pre, noise);
    covered += p.rule >= 0;
    // Every instance of every schema of this action: the action's arguments, then each
    // binding of the rule's deictic references.
    const State s = m.WithStaticFacts(Translate(pre, v, w));
    const Facts facts = Facts::Derive(w, s).value();
    std::vector<Prediction> applicable;
    for (const ExportedSchema& schema : exported.schemas) {
      if (schema.action != action.symbol) continue;
      GroundAtom g = action;
      g.symbol = *w.Find(schema.name);
      g.arity = static_cast<uint8_t>(action.arity + schema.deictic.size());
      const size_t n = s.objects().size(), refs = schema.deictic.size();
      for (size_t code = 0, end = refs == 0 ? 1 : static_cast<size_t>(std::pow(n, refs)); code < end; ++code) {
        for (size_t k = 0, c = code; k < refs; ++k, c /= n) g.args[action.arity + k] = s.objects()[c % n];
        Prediction q = Predict(m.rules, s, facts, g);
        if (q.rule >= 0) applicable.push_back(std::move(q));
      }
    }
    // At most one instance applies (exactly one where the original has a rule or, under
    // kDeadEnd, a default rule that can die — unless all it does is nothing, which the import
    // leaves to its own default rule).
    EXPECT_LE(applicable.size(), 1u) << ToString(v, action) << " in " << ToString(v, pre);
    if (noise == NoiseMapping::kDeadEnd) {
      EXPECT_EQ(applicable.size(), 1u) << ToString(v, action) << " in " << ToString(v, pre);
    }
    // The PPDDL side's distribution in the original vocabulary; `dead` is the noise bin.
    Prediction q;
    if (applicable.empty()) {
      q.successors.emplace_back(pre, 1.0);
    } else {
      for (const auto& [succ, prob] : applicable.front().successors) {
        if (dead && succ.Holds(GroundAtom(*dead, {}))) {
          q.noise += prob;
          continue;
        }
        State back = Translate(succ, w, v);
        bool merged = false;
        for (auto& [t2, r] : q.successors) {
          if (t2 == back) {
            r += prob;
            merged = true;
          }
        }
        if (!merged) q.successors.emplace_back(back, prob);
      }
    }
    const double vd = VariationalDistance(p, q);
    *max_vd = std::max(*max_vd, vd);
    total += vd;
    world.Step(action, rng).value();
  }
  EXPECT_GT(covered, pairs / 10) << "too few pairs covered by a rule for the test to mean much";
  return total / pairs;
}

TEST(PpddlExport, SlipperyRulesRoundTripWithVariationalDistanceZero) {
  for (NoiseMapping noise : {NoiseMapping::kDeadEnd, NoiseMapping::kNoChange}) {
    SCOPED_TRACE(NoiseMappingName(noise));
    double max_vd = 1;
    const double mean = RoundTripDistance(noise, 1000, &max_vd);
    if (noise == NoiseMapping::kDeadEnd) {
      // Every probability is written and read back as the same double.
      EXPECT_EQ(mean, 0.0);
      EXPECT_EQ(max_vd, 0.0);
    } else {
      // The noise mass comes back as 1 - (the outcomes' sum), which differs from the noise
      // probability plus the no-change one in the last bit (measured: at most 1.4e-17).
      EXPECT_LT(max_vd, 1e-15);
    }
  }
}

TEST(PpddlExport, WritesSchemasWithUniqueDeicticReferences) {
  const RulesWorldDescription truth =
      LoadRulesWorld(Slippery("symbols.dat"), Slippery("rules.dat"), Slippery("state.dat")).value();
  ExportOptions options;
  options.noise = NoiseMapping::kDeadEnd;
  ASSERT_OK_AND_ASSIGN(Exported e, ExportPpddl(*truth.vocabulary, truth.rules, options, &truth.initial));
  const std::string text = WriteDomain(e.domain);
  // Rule 1: grab(X) : block(X) clear(X) on(X Y) inhandNil(), its reference Y a parameter.
  const Action& grab = e.domain.actions.at(0);
  EXPECT_EQ(grab.name, "grab-rule1");
  EXPECT_EQ(WriteFormula(*grab.precondition),
            "(and (block ?x) (on ?x ?y) (forall (?q1) (not (on ?q1 ?x))) (forall (?q2) (not (inhand ?q2))) "
            "(not (= ?y ?x)) (forall (?q3) (not (and (block ?x) (on ?x ?q3) (forall (?q4) (not (on ?q4 ?x))) "
            "(forall (?q5) (not (inhand ?q5))) (not (= ?q3 ?x)) (not (= ?q3 ?y))))) "
            "(not (and (block ?x) (not (forall (?q6) (not (on ?q6 ?x)))))) (not (dead)))");
  EXPECT_EQ(WriteEffect(*grab.effect),
            "(probabilistic 0.78 (and (inhand ?x) (not (on ?x ?y))) 0.2 (and) 0.02 (dead))");
  // The default rule of each action, and `dead`.
  EXPECT_NE(text.find("(:action grab-default"), std::string::npos);
  EXPECT_NE(text.find("(probabilistic 0.01 (dead))"), std::string::npos);
  EXPECT_EQ(e.schemas.size(), 6u);
  // What the export writes reads back and writes again the same.
  ASSERT_OK_AND_ASSIGN(Document d, ParseDocument(text, "domain.pddl"));
  EXPECT_EQ(WriteDomain(d.domains.at(0)), text);
  EXPECT_EQ(d.domains[0].requirements.size(), 5u);
}

TEST(PpddlExport, NoChangeLeavesTheNoiseMassUnassigned) {
  const RulesWorldDescription truth =
      LoadRulesWorld(Slippery("symbols.dat"), Slippery("rules.dat"), Slippery("state.dat")).value();
  ASSERT_OK_AND_ASSIGN(Exported e, ExportPpddl(*truth.vocabulary, truth.rules, ExportOptions{}, &truth.initial));
  EXPECT_EQ(e.schemas.size(), 4u);  // no default schemas
  EXPECT_TRUE(e.dead_predicate.empty());
  EXPECT_EQ(WriteEffect(*e.domain.actions.at(0).effect), "(probabilistic 0.78 (and (inhand ?x) (not (on ?x ?y))) 0.2 (and))");
  EXPECT_EQ(WriteDomain(e.domain).find("dead"), std::string::npos);
}

TEST(PpddlExport, RefusesWhatPpddlCannotSayNamingSymbolAndRule) {
  const Vocabulary v = testing::DeskVocabulary();
  auto refused = [&](const std::string& context) {
    RuleSet rs;
    rs.rules.push_back(MustParseRule(v, "grab(X)", "clear(X)", {"1 inhand(X)"}));
    rs.rules.push_back(MustParseRule(v, "grab(X)", context, {"1 inhand(X)"}));
    auto e = ExportPpddl(v, rs, ExportOptions{});
    return e.ok() ? std::string("exported") : e.error().message();
  };
  EXPECT_EQ(refused("height(X)=2"),
            "rule 2 (grab(X) : height(X)=2): 'height' is a function (count), which PPDDL 1.0 cannot express");
  EXPECT_EQ(refused("aboveNotable(X Y)"),
            "rule 2 (grab(X) : aboveNotable(X Y)): 'above' (used by 'aboveNotable') is a transclosure, which "
            "PPDDL 1.0 cannot express");
  EXPECT_EQ(refused("size(X)<3"), "rule 2 (grab(X) : size(X)<3): 'size' is a function (primitive), which PPDDL 1.0 cannot express");
  // The same vocabulary exports when no rule uses those symbols.
  EXPECT_EQ(refused("on(X Y) onBox(Y)"), "exported");
  // A goal is held to the same.
  RuleSet none;
  const State state = MustParseState(v, "table(60) block(61) on(61 60)");
  std::vector<Literal> goal = {MustParseRule(v, "grab(X)", "sum_height()=2", {"1 <noise>"}).context[0]};
  goal[0].relation = Relation::kEqual;
  auto e = ExportPpddl(v, none, ExportOptions{}, &state, &goal);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().message(), "the goal: 'sum_height' is a function (sum), which PPDDL 1.0 cannot express");
}

TEST(PpddlExport, RefusesNamesPpddlCannotCarry) {
  const Vocabulary v = MustParseSymbols("go 1 action binary\non 2 primitive binary\nOn 1 primitive binary\n");
  auto e = ExportPpddl(v, RuleSet{}, ExportOptions{});
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().message(), "names 'on' and 'On' differ only in case, which PPDDL does not distinguish");
  const Vocabulary u = MustParseSymbols("go 1 action binary\n_p 1 primitive binary\n");
  EXPECT_EQ(ExportPpddl(u, RuleSet{}, ExportOptions{}).error().message(), "predicate '_p' is not a PPDDL name");
}

// rulelab applies an outcome's changes in order (the delete after the add wins where they meet);
// PPDDL deletes first. The export guards the add, and the import reads it back faithfully.
TEST(PpddlExport, AnAddThatALaterDeleteUndoesIsGuarded) {
  const Vocabulary v = MustParseSymbols("move 2 action binary\np 1 primitive binary\n");
  RuleSet rs;
  rs.rules.push_back(MustParseRule(v, "move(X Y)", "", {"1 p(X) -p(Y)"}));
  rs.default_noise_probability = 0;
  const State state = MustParseState(v, "p(1) p(2)");
  ASSERT_OK_AND_ASSIGN(Exported e, ExportPpddl(v, rs, ExportOptions{}, &state));
  EXPECT_EQ(WriteEffect(*e.domain.actions.at(0).effect), "(and (when (not (= ?x ?y)) (p ?x)) (not (p ?y)))");
  ASSERT_OK_AND_ASSIGN(Model m, ThroughPpddl(v, rs, state, NoiseMapping::kNoChange));
  for (const auto& [x, y] : std::vector<std::pair<ObjectId, ObjectId>>{{1, 1}, {1, 2}, {2, 1}}) {
    GroundAtom a(*v.Find("move"), {x, y});
    const Prediction p = Predict(v, rs, state, a).value();
    GroundAtom b(*m.vocabulary->Find("move-rule1"), {x, y});
    const Prediction q = Predict(*m.vocabulary, m.rules, m.WithStaticFacts(Translate(state, v, *m.vocabulary)), b).value();
    ASSERT_EQ(q.successors.size(), 1u);
    EXPECT_EQ(Translate(q.successors[0].first, *m.vocabulary, v), p.successors.at(0).first) << x << " " << y;
  }
}

TEST(PpddlExport, WritesAProblemWithGoalAndReward) {
  const RulesWorldDescription truth =
      LoadRulesWorld(Slippery("symbols.dat"), Slippery("rules.dat"), Slippery("state.dat")).value();
  const Vocabulary& v = *truth.vocabulary;
  std::vector<Literal> goal = MustParseRule(v, "grab(X)", "on(12 14) clear(12) -inhand(13)", {"1 <noise>"}).context;
  ExportOptions options;
  options.goal_reward = 10;
  options.problem_name = "tower";
  ASSERT_OK_AND_ASSIGN(Exported e, ExportPpddl(v, truth.rules, options, &truth.initial, &goal));
  const std::string problem = WriteProblem(*e.problem);
  EXPECT_NE(problem.find("(:objects o10 o11 o12 o13 o14 o15 o16)"), std::string::npos) << problem;
  EXPECT_NE(problem.find("(:goal (and (on o12 o14) (forall (?q1) (not (on ?q1 o12))) (not (inhand o13))))"),
            std::string::npos)
      << problem;
  EXPECT_NE(problem.find("(:goal-reward 10)\n  (:metric maximize (reward))"), std::string::npos) << problem;
  // It imports back: the same objects (o<id> keeps the id) and goal.
  ASSERT_OK_AND_ASSIGN(Document d, ParseDocument(WriteDomain(e.domain), "domain.pddl"));
  ASSERT_OK_AND_ASSIGN(Document p, ParseDocument(problem, "problem.pddl"));
  ASSERT_OK_AND_ASSIGN(Model m, Import(d.domains[0], p.problems[0]));
  EXPECT_EQ(m.initial.objects(), truth.initial.objects());
  EXPECT_EQ(m.goal.size(), 3u);
  EXPECT_EQ(*m.goal_reward, 10);
}

TEST(PpddlExport, ProbabilitiesAreWrittenSoThatTheyAddUpToAtMostOne) {
  EXPECT_EQ(ProbabilityText(1e-05), "0.00001");
  EXPECT_EQ(ProbabilityText(0.78), "0.78");
  EXPECT_EQ(ProbabilityText(1), "1");
  // Three doubles that sum to 1 only within rounding: the texts must add up to at most 1
  // exactly, as mdpsim adds them as rationals.
  const Vocabulary v = MustParseSymbols("go 0 action binary\np 0 primitive binary\nq 0 primitive binary\n");
  RuleSet rs;
  Rule r = MustParseRule(v, "go()", "", {"0.5 p()", "0.5 q()"});
  r.outcomes[0].probability = 0.1 + 0.2;              // 0.30000000000000004
  r.outcomes[1].probability = 0.7000000000000001;
  r.outcomes.push_back(Outcome{{}, 0});
  rs.rules.push_back(r);
  ASSERT_OK_AND_ASSIGN(Exported e, ExportPpddl(v, rs, ExportOptions{}));
  EXPECT_EQ(WriteEffect(*e.domain.actions.at(0).effect), "(probabilistic 0.30000000000000004 (p) 0.69999999999999996 (q))");
}

}  // namespace
}  // namespace rulelab::ppddl
