#include "engine/learn/search.h"

#include <deque>

namespace rulelab::learn {

namespace {
constexpr double kImprovement = 1e-9;  // a step must gain at least this much
}

double DefaultOperatorWeight(const std::string& name) {
  // Drops are cheap and usually right after an explanation; the function operators only
  // matter in domains with functions (they propose nothing otherwise).
  if (name == "ExplainExperiences") return 4;
  if (name == "DropContextLiterals") return 4;
  if (name == "DropReferences" || name == "DropRules") return 2;
  if (name == "SplitOnLiterals" || name == "AddLiterals" || name == "AddReferences") return 2;
  return 1;
}

int DefaultOperatorTier(const std::string& name) {
  return name == "AddNarrowedReferences" || name == "DropAndSplitOnLiterals" ? 2 : 1;
}

RuleSearch::RuleSearch() : operators_(MakeAllOperators()) {
  for (const auto& op : operators_) {
    weights_.push_back(DefaultOperatorWeight(op->name()));
    tiers_.push_back(DefaultOperatorTier(op->name()));
  }
}

RuleSearch::RuleSearch(std::vector<std::unique_ptr<SearchOperator>> operators, std::vector<double> weights)
    : operators_(std::move(operators)), weights_(std::move(weights)), tiers_(operators_.size(), 1) {}

SearchStatistics RuleSearch::MakeStatistics() const {
  SearchStatistics s;
  for (size_t i = 0; i < operators_.size(); ++i) {
    OperatorStatistics o;
    o.name = operators_[i]->name();
    o.weight = weights_[i];
    s.operators.push_back(o);
  }
  return s;
}

Hypothesis RuleSearch::Run(SearchContext& ctx, Hypothesis h, const SearchParameters& p, Rng& rng,
                           SearchStatistics* stats) const {
  SearchStatistics local;
  if (!stats) stats = &local;
  if (stats->operators.size() != operators_.size()) *stats = MakeStatistics();
  double score = h.Score(ctx.data, ctx.score);
  stats->initial_score = score;
  std::vector<bool> applicable(operators_.size(), true);
  std::deque<size_t> recent;  // operators of the last accepted steps
  std::vector<Candidate> candidates;
  for (int step = 0; step < p.max_steps; ++step) {
    // Choose among the operators of the lowest tier that have not failed since the last
    // improvement.
    std::vector<double> w(operators_.size(), 0.0);
    double total = 0;
    for (int tier = 1; tier <= p.max_tier && total <= 0; ++tier) {
      for (size_t i = 0; i < operators_.size(); ++i) {
        if (tiers_[i] != tier || !applicable[i] || weights_[i] <= 0) continue;
        w[i] = weights_[i];
        for (size_t r : recent) {
          if (r == i) w[i] += p.success_bonus;
        }
        total += w[i];
      }
    }
    if (total <= 0) break;
    double u = rng.Uniform() * total;
    size_t op = 0;
    for (size_t i = 0; i < w.size(); ++i) {
      if (w[i] <= 0) continue;
      op = i;  // the last positive weight catches rounding at the top end
      if (u < w[i]) break;
      u -= w[i];
    }
    ++stats->steps;
    OperatorStatistics& os = stats->operators[op];
    ++os.applied;
    const auto t0 = Clock::now();
    candidates.clear();
    operators_[op]->Propose(ctx, h, candidates);
    os.candidates += static_cast<long long>(candidates.size());
    // Score every candidate; the first best one wins.
    int best = -1;
    double best_score = score;
    for (size_t c = 0; c < candidates.size(); ++c) {
      const double s = candidates[c].Apply(h).Score(ctx.data, ctx.score);
      if (s > best_score + kImprovement) {
        best_score = s;
        best = static_cast<int>(c);
      }
    }
    os.seconds += SecondsSince(t0);
    if (best < 0) {
      applicable[op] = false;
      continue;
    }
    h = candidates[static_cast<size_t>(best)].Apply(h);
    score = best_score;
    ++os.accepted;
    ++stats->accepted;
    std::fill(applicable.begin(), applicable.end(), true);
    recent.push_back(op);
    if (static_cast<int>(recent.size()) > p.success_window) recent.pop_front();
    if (step + 1 == p.max_steps) stats->hit_step_cap = true;  // stopped while still improving
  }
  stats->final_score = score;
  return h;
}

}  // namespace rulelab::learn
