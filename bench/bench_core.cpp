// Benchmarks of the relational core on libPRADA's scale data (data/libprada/scale: 23
// symbols, 161 states of 20 objects, 160 transitions, 13 learned rules): derivation, preparing
// experiences, scoring a rule set, coverage per (rule, experience), and parsing the files.
// Results and the command that produced them: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/formats/prada_experiences.h"
#include "engine/formats/prada_rules.h"
#include "engine/formats/prada_symbols.h"
#include "engine/formats/prada_text.h"
#include "engine/logic/coverage.h"
#include "engine/logic/facts.h"
#include "engine/logic/score.h"

namespace rulelab {
namespace {

std::string DataPath(const std::string& relative) {
  return std::string(RULELAB_SOURCE_DIR) + "/data/libprada/" + relative;
}

template <class T>
T OrDie(Result<T> r) {
  if (!r.ok()) {
    std::fprintf(stderr, "bench_core: %s\n", r.error().message().c_str());
    std::exit(1);
  }
  return std::move(r).value();
}

// The scale data, loaded once and shared by every benchmark.
struct Scale {
  std::string symbols_text, samples_text, rules_text;
  Vocabulary vocabulary;
  prada::ExperienceFile file;
  RuleSet rules;
  std::vector<PreparedExperience> prepared;
  ScoreParameters parameters{0.5, 1e-8, 1e-9};

  Scale() {
    symbols_text = OrDie(prada::ReadFile(DataPath("scale/scaleSymbols.dat")));
    samples_text = OrDie(prada::ReadFile(DataPath("scale/scaleSamples.dat")));
    rules_text = OrDie(prada::ReadFile(DataPath("scale/libprada_learned_rules.dat")));
    vocabulary = OrDie(prada::ParseSymbols(symbols_text, "scaleSymbols.dat"));
    file = OrDie(prada::ParseExperiences(vocabulary, samples_text, "scaleSamples.dat"));
    rules = OrDie(prada::ParseRules(vocabulary, rules_text, "libprada_learned_rules.dat"));
    prepared = OrDie(PrepareAll(vocabulary, file.experiences));
  }
};

const Scale& Data() {
  static const Scale* scale = new Scale();  // never destroyed: Facts point into it
  return *scale;
}

// Facts::Derive of every state of the scale data (primitives plus 11 derived symbols).
void BM_DeriveScaleStates(benchmark::State& state) {
  const Scale& d = Data();
  for (auto _ : state) {
    for (const prada::StateLine& line : d.file.states) {
      auto facts = Facts::Derive(d.vocabulary, line.state);
      benchmark::DoNotOptimize(facts);
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * d.file.states.size()));
  state.counters["states"] = static_cast<double>(d.file.states.size());
}
BENCHMARK(BM_DeriveScaleStates);

// Prepare of every scale experience: unify objects, derive the pre-state, index the
// post-state's primitives, count the primitive changes.
void BM_PrepareScaleExperiences(benchmark::State& state) {
  const Scale& d = Data();
  for (auto _ : state) {
    auto prepared = PrepareAll(d.vocabulary, d.file.experiences);
    benchmark::DoNotOptimize(prepared);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * d.file.experiences.size()));
}
BENCHMARK(BM_PrepareScaleExperiences);

// ScoreRuleSet of libPRADA's 13 learned scale rules on the 160 prepared experiences: coverage
// of every (rule, experience) pair, explanation by every outcome of the covering rule, and
// the default rule.
void BM_ScoreScaleRules(benchmark::State& state) {
  const Scale& d = Data();
  for (auto _ : state) {
    RuleSetScore s = ScoreRuleSet(d.rules, d.prepared, d.parameters);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * d.prepared.size()));
  state.counters["score"] = ScoreRuleSet(d.rules, d.prepared, d.parameters).score;
}
BENCHMARK(BM_ScoreScaleRules);

// ContextMatcher::Covers for every (rule, experience) pair, matchers built once.
void BM_CoversPerRuleExperience(benchmark::State& state) {
  const Scale& d = Data();
  std::vector<ContextMatcher> matchers;
  for (const Rule& r : d.rules.rules) matchers.emplace_back(r);
  int64_t covered = 0;
  for (auto _ : state) {
    for (const ContextMatcher& m : matchers) {
      for (const PreparedExperience& e : d.prepared) {
        Binding b;
        covered += m.Covers(e.pre, e.action, &b);
      }
    }
  }
  benchmark::DoNotOptimize(covered);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * matchers.size() * d.prepared.size()));
  state.counters["pairs"] = static_cast<double>(matchers.size() * d.prepared.size());
}
BENCHMARK(BM_CoversPerRuleExperience);

// Building the ContextMatchers of the 13 rules (done once per rule per scoring pass).
void BM_BuildContextMatchers(benchmark::State& state) {
  const Scale& d = Data();
  for (auto _ : state) {
    for (const Rule& r : d.rules.rules) {
      ContextMatcher m(r);
      benchmark::DoNotOptimize(m);
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * d.rules.rules.size()));
}
BENCHMARK(BM_BuildContextMatchers);

// Parsing scaleSymbols.dat (23 symbols, 1.2 kB).
void BM_ParseScaleSymbols(benchmark::State& state) {
  const Scale& d = Data();
  for (auto _ : state) {
    auto v = prada::ParseSymbols(d.symbols_text, "scaleSymbols.dat");
    benchmark::DoNotOptimize(v);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * d.symbols_text.size()));
}
BENCHMARK(BM_ParseScaleSymbols);

// Parsing scaleSamples.dat (161 state lines, 160 actions).
void BM_ParseScaleSamples(benchmark::State& state) {
  const Scale& d = Data();
  for (auto _ : state) {
    auto f = prada::ParseExperiences(d.vocabulary, d.samples_text, "scaleSamples.dat");
    benchmark::DoNotOptimize(f);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * d.samples_text.size()));
}
BENCHMARK(BM_ParseScaleSamples);

// Parsing libprada_learned_rules.dat of the scale data (14 rules with the default rule).
void BM_ParseScaleRules(benchmark::State& state) {
  const Scale& d = Data();
  for (auto _ : state) {
    auto r = prada::ParseRules(d.vocabulary, d.rules_text, "libprada_learned_rules.dat");
    benchmark::DoNotOptimize(r);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * d.rules_text.size()));
}
BENCHMARK(BM_ParseScaleRules);

}  // namespace
}  // namespace rulelab
