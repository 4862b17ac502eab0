// Benchmarks of planning with NID rules (issue 12): grounding a rule set in a state, one PRADA
// decision, one UCT decision, and the exact evaluation of a plan, on the slippery blocks world
// (data/worlds/slippery, 6 blocks, its true rules) and on libPRADA's planning demo
// (data/libprada/desktop/plan_rules.dat + plan_state.dat). Figures, machine and command:
// docs/planning.md and docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/formats/prada_experiences.h"
#include "engine/formats/prada_rules.h"
#include "engine/formats/prada_symbols.h"
#include "engine/formats/prada_text.h"
#include "engine/plan/exact.h"
#include "engine/plan/grounding.h"
#include "engine/plan/planner.h"

namespace rulelab::plan {
namespace {

template <class T>
T OrDie(Result<T> r) {
  if (!r.ok()) {
    std::fprintf(stderr, "bench_plan: %s\n", r.error().message().c_str());
    std::exit(1);
  }
  return std::move(r).value();
}

// A planning problem: vocabulary, rules, state and goal, loaded once.
struct Problem {
  Vocabulary vocabulary;
  RuleSet rules;
  State state;
  Task task;

  Problem(const std::string& dir, const std::string& symbols, const std::string& rules_file,
          const std::string& state_file, const std::string& goal) {
    const std::string root = std::string(RULELAB_SOURCE_DIR) + "/data/" + dir + "/";
    vocabulary = OrDie(prada::ReadSymbols(root + symbols));
    rules = OrDie(prada::ReadRules(vocabulary, root + rules_file));
    const std::string text = OrDie(prada::ReadFile(root + state_file));
    for (std::string_view line : prada::SplitLines(text)) {
      if (line.empty() || line[0] == '#') continue;
      state = OrDie(prada::ParseStateLine(vocabulary, line, state_file)).state;
      break;
    }
    task = OrDie(ParseGoalTask(vocabulary, state, goal));
  }
};

// The two anchors: libPRADA's demo, and a tower of 3 in the slippery world from its
// initial state (two towers and two single blocks), whose goal lies beyond the horizon.
const Problem& Demo() {
  static const Problem* p = new Problem("libprada/desktop", "symbols.dat", "plan_rules.dat", "plan_state.dat",
                                        "on(66 69) on(69 67)");
  return *p;
}
const Problem& SlipperyNear() {
  static const Problem* p = new Problem("worlds/slippery", "symbols.dat", "rules.dat", "state.dat", "on(16 15) on(15 14)");
  return *p;
}
const Problem& SlipperyFar() {
  static const Problem* p = new Problem("worlds/slippery", "symbols.dat", "rules.dat", "state.dat", "on(15 11) on(16 15)");
  return *p;
}

void BM_Ground(benchmark::State& st, const Problem* p) {
  size_t rules = 0;
  for (auto _ : st) {
    GroundModel m = OrDie(GroundModel::Build(p->vocabulary, p->rules, p->state));
    rules = m.rules().size();
    benchmark::DoNotOptimize(m);
  }
  st.counters["ground_rules"] = static_cast<double>(rules);
}

void BM_Decision(benchmark::State& st, const Problem* p, PlannerKind kind, int threads) {
  PlannerParameters params;
  params.kind = kind;
  params.threads = threads;
  auto planner = MakePlanner(p->vocabulary, p->rules, params);
  uint64_t seed = 1;
  double found = 0, n = 0;
  for (auto _ : st) {
    PlanResult r = OrDie(planner->Plan(p->state, p->task, seed++));
    found += r.action ? 1 : 0;
    ++n;
  }
  st.counters["with_action"] = found / n;
}

void BM_Exact(benchmark::State& st, const Problem* p) {
  std::vector<GroundAtom> plan;
  for (const char* a : {"grab(69)", "puton(67)", "grab(66)", "puton(69)"}) {
    plan.push_back(OrDie(prada::ParseAction(p->vocabulary, a, "bench")));
  }
  for (auto _ : st) {
    PlanEvaluation e = OrDie(EvaluatePlan(p->vocabulary, p->rules, p->state, plan, p->task, 0.95));
    benchmark::DoNotOptimize(e);
  }
}

BENCHMARK_CAPTURE(BM_Ground, demo, &Demo())->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ground, slippery, &SlipperyNear())->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Decision, prada_demo, &Demo(), PlannerKind::kPrada, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Decision, prada_demo_2threads, &Demo(), PlannerKind::kPrada, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Decision, aprada_demo, &Demo(), PlannerKind::kAPrada, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Decision, uct_demo, &Demo(), PlannerKind::kUct, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Decision, prada_slippery_near, &SlipperyNear(), PlannerKind::kPrada, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Decision, prada_slippery_far, &SlipperyFar(), PlannerKind::kPrada, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Decision, uct_slippery_near, &SlipperyNear(), PlannerKind::kUct, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Exact, demo_plan, &Demo())->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rulelab::plan
