#include "engine/learn/multistart.h"

#include <algorithm>
#include <atomic>
#include <thread>

namespace rulelab::learn {

uint64_t StartSeed(uint64_t seed, int start) {
  // splitmix64 of the pair, so that nearby seeds and starts give unrelated streams.
  uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (static_cast<uint64_t>(start) + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// An extra start's own search machinery, kept between calls so its cache stays warm.
struct MultiStartSearch::Start {
  PhaseProfile profile;
  RuleEvaluator evaluator;
  RuleSearch search;
  // The result of the last Run.
  Hypothesis best;
  double score = 0;
  SearchStatistics stats;
  Start(const Dataset& data, const OutcomeParameters& outcomes) : evaluator(data, outcomes, &profile) {}
};

MultiStartSearch::MultiStartSearch(const Dataset& data, const OutcomeParameters& outcomes,
                                   MultiStartParameters parameters)
    : data_(data), outcomes_(outcomes), parameters_(parameters) {
  for (int k = 1; k < parameters_.starts; ++k) starts_.push_back(std::make_unique<Start>(data_, outcomes_));
}

MultiStartSearch::~MultiStartSearch() = default;

void MultiStartSearch::Trim(size_t limit) {
  for (auto& s : starts_) s->evaluator.Trim(limit);
}

namespace {

void Accumulate(SearchStatistics& into, const SearchStatistics& s) {
  if (into.operators.size() != s.operators.size()) return;
  for (size_t i = 0; i < s.operators.size(); ++i) {
    into.operators[i].applied += s.operators[i].applied;
    into.operators[i].candidates += s.operators[i].candidates;
    into.operators[i].accepted += s.operators[i].accepted;
    into.operators[i].seconds += s.operators[i].seconds;
  }
  into.steps += s.steps;
  into.accepted += s.accepted;
  into.hit_step_cap = into.hit_step_cap || s.hit_step_cap;
}

void Accumulate(PhaseProfile& into, const PhaseProfile& p) {
  into.coverage_seconds += p.coverage_seconds;
  into.outcome_seconds += p.outcome_seconds;
  into.fitting_seconds += p.fitting_seconds;
  into.scoring_seconds += p.scoring_seconds;
  into.rules_evaluated += p.rules_evaluated;
  into.cache_hits += p.cache_hits;
  into.coverage_tests += p.coverage_tests;
}

}  // namespace

Hypothesis MultiStartSearch::Curriculum(Start& s, const SearchContext& context, const SearchParameters& p, Rng& rng) {
  const size_t n = data_.size();
  std::vector<size_t> sizes;  // ascending prefix sizes below n
  for (size_t m = n / 2; m >= std::max<size_t>(parameters_.curriculum_first, 1); m /= 2) sizes.insert(sizes.begin(), m);
  std::vector<Rule> rules;  // the rules found so far (actions and contexts)
  for (size_t m : sizes) {
    Dataset prefix(data_.vocabulary());
    for (size_t i = 0; i < m; ++i) {
      if (!prefix.Add(data_.at(i)).ok()) return Hypothesis();
    }
    RuleEvaluator evaluator(prefix, outcomes_, &s.profile);
    std::vector<EvaluationPtr> start;
    for (const Rule& r : rules) {
      if (EvaluationPtr ev = evaluator.Evaluate(r)) start.push_back(ev);
    }
    SearchContext ctx{prefix, evaluator, context.score, context.parameters, nullptr};
    // The prefixes only seed the last search: the first tier of operators is enough there.
    SearchParameters first_tier = p;
    first_tier.max_tier = 1;
    const Hypothesis h = s.search.Run(ctx, Hypothesis(std::move(start)), first_tier, rng, &s.stats);
    rules.clear();
    for (const EvaluationPtr& r : h.rules()) rules.push_back(r->rule);
  }
  std::vector<EvaluationPtr> start;
  for (const Rule& r : rules) {
    if (EvaluationPtr ev = s.evaluator.Evaluate(r)) start.push_back(ev);
  }
  return Hypothesis(std::move(start));
}

Hypothesis MultiStartSearch::Run(SearchContext& context, const RuleSearch& search, const SearchParameters& p, Rng& rng,
                                 uint64_t seed, SearchStatistics* stats, PhaseProfile* profile) {
  SearchStatistics local;
  if (!stats) stats = &local;
  // Every start searches with the first tier of operators; the winner alone is polished with
  // the second tier's wider and dearer neighbourhoods.
  SearchParameters first_tier = p;
  first_tier.max_tier = 1;
  // Start k >= 1 on its own evaluator and generator.
  auto run_extra = [&](size_t k) {
    Start& s = *starts_[k - 1];
    s.profile = PhaseProfile();
    s.stats = s.search.MakeStatistics();
    Rng start_rng(StartSeed(seed, static_cast<int>(k)));
    SearchContext ctx{context.data, s.evaluator, context.score, context.parameters, nullptr};
    Hypothesis from;
    if (k == 1 && parameters_.curriculum) from = Curriculum(s, context, first_tier, start_rng);
    s.best = s.search.Run(ctx, std::move(from), first_tier, start_rng, &s.stats);
    s.score = s.best.Score(context.data, context.score);
  };
  const size_t extra = starts_.size();
  size_t threads = parameters_.threads > 0 ? static_cast<size_t>(parameters_.threads)
                                           : std::max(1u, std::thread::hardware_concurrency());
  threads = std::min(threads, extra + 1);
  // Start 0 runs here; the extra starts are shared out to the workers (and to this thread
  // once start 0 is done) in order of k.
  std::atomic<size_t> next{1};
  auto worker = [&]() {
    for (size_t k = next++; k <= extra; k = next++) run_extra(k);
  };
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  SearchStatistics first = search.MakeStatistics();
  Hypothesis best = search.Run(context, Hypothesis(), first_tier, rng, &first);
  double best_score = best.Score(context.data, context.score);
  worker();
  for (std::thread& t : pool) t.join();

  Accumulate(*stats, first);
  if (stats->operators.empty()) *stats = first;
  int winner = 0;
  for (size_t k = 1; k <= extra; ++k) {
    const Start& s = *starts_[k - 1];
    Accumulate(*stats, s.stats);
    if (profile) Accumulate(*profile, s.profile);
    if (s.score > best_score) {  // strictly: ties go to the earlier start
      best_score = s.score;
      winner = static_cast<int>(k);
    }
  }
  stats->starts = static_cast<int>(extra) + 1;
  stats->best_start = winner;
  stats->initial_score = first.initial_score;
  stats->final_score = best_score;
  if (winner > 0) {
    // The caller keeps evaluations of its own evaluator: re-evaluate the winner's rules there
    // (the same values, since an evaluation is a function of the rule and the data).
    std::vector<EvaluationPtr> rules;
    for (const EvaluationPtr& r : starts_[static_cast<size_t>(winner) - 1]->best.rules()) {
      EvaluationPtr mine = context.evaluator.Evaluate(r->rule);
      rules.push_back(mine ? mine : r);
    }
    best = Hypothesis(std::move(rules));
  }
  if (p.max_tier > 1) {
    SearchStatistics polish = search.MakeStatistics();
    best = search.Run(context, std::move(best), p, rng, &polish);
    Accumulate(*stats, polish);
    stats->final_score = polish.final_score;
  }
  return best;
}

}  // namespace rulelab::learn
