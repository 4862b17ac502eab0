#include "engine/learn/outcomes.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>
#include <numeric>

#include "engine/learn/fit.h"

namespace rulelab::learn {

namespace {

// Literal args from ground args via the inverse binding; false if an object is unbound.
bool Variabilise(const GroundAtom& atom, const Facts& pre, const std::vector<int>& var_of_object, Literal* l) {
  *l = Literal();  // unused argument slots must be default, or equal literals compare unequal
  l->symbol = atom.symbol;
  l->arity = atom.arity;
  for (int i = 0; i < atom.arity; ++i) {
    const int local = pre.IndexOf(atom.args[static_cast<size_t>(i)]);
    if (local < 0 || var_of_object[static_cast<size_t>(local)] < 0) return false;
    l->args[static_cast<size_t>(i)] = Term::Var(var_of_object[static_cast<size_t>(local)]);
  }
  return true;
}

bool HasAnyValueLiteral(const Rule& rule, const Literal& l) {
  for (const Literal& c : rule.context) {
    if (c.relation == Relation::kAnyValue && c.symbol == l.symbol && c.args == l.args) return true;
  }
  return false;
}

// Two outcomes contradict when they give one atom different post-values.
bool Contradict(const std::vector<Literal>& a, const std::vector<Literal>& b) {
  for (const Literal& x : a) {
    for (const Literal& y : b) {
      if (x.symbol == y.symbol && x.args == y.args && (x.relation != y.relation || x.value != y.value)) return true;
    }
  }
  return false;
}

std::vector<Literal> Union(const std::vector<Literal>& a, const std::vector<Literal>& b) {
  std::vector<Literal> u = a;
  u.insert(u.end(), b.begin(), b.end());
  CanonicalizeLiterals(u);
  return u;
}

// The outcome-set search state: candidate literal sets, each with the covered experiences
// it explains as a bit mask column (bit = position in `covered`).
class OutcomeSearch {
 public:
  OutcomeSearch(const Rule& rule, const Dataset& data, const std::vector<CoveredExperience>& covered,
                const OutcomeParameters& p, FitCache* fits)
      : rule_(rule), data_(data), covered_(covered), p_(p), fits_(fits) {}

  // Index of the candidate with these literals, computing its explanation column once.
  int Candidate(const std::vector<Literal>& literals) {
    auto it = index_.find(literals);
    if (it != index_.end()) return it->second;
    Column column(covered_.size(), false);
    Outcome o;
    o.changes = literals;
    for (size_t k = 0; k < covered_.size(); ++k) {
      const PreparedExperience& e = data_.at(covered_[k].index);
      column[k] = Explains(o, covered_[k].binding, e.pre, e.post, e.num_changes);
    }
    const int id = static_cast<int>(literals_.size());
    literals_.push_back(literals);
    columns_.push_back(std::move(column));
    index_.emplace(literals, id);
    return id;
  }

  struct Evaluation {
    FitResult fit;
    double objective = 0;
    int literals = 0;
  };

  // The fitted objective of an outcome set (candidate ids, at most 64).
  Evaluation Evaluate(const std::vector<int>& set) const {
    // Group experiences by the set of outcomes (positions in `set`) explaining them, as bit
    // masks: sort (mask, weight) pairs and merge runs.
    std::vector<std::pair<uint64_t, double>> masks(covered_.size());
    for (size_t k = 0; k < covered_.size(); ++k) {
      uint64_t mask = 0;
      for (size_t j = 0; j < set.size(); ++j) {
        if (columns_[static_cast<size_t>(set[j])][k]) mask |= uint64_t{1} << j;
      }
      masks[k] = {mask, data_.weight(covered_[k].index)};
    }
    std::sort(masks.begin(), masks.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<ExplanationPattern> patterns;
    for (size_t k = 0; k < masks.size();) {
      ExplanationPattern p;
      const uint64_t mask = masks[k].first;
      for (; k < masks.size() && masks[k].first == mask; ++k) p.weight += masks[k].second;
      for (int j = 0; j < 64; ++j) {
        if (mask >> j & 1) p.outcomes.push_back(j);
      }
      patterns.push_back(std::move(p));
    }
    Evaluation ev;
    const auto t0 = std::chrono::steady_clock::now();
    const int k = static_cast<int>(set.size());
    ev.fit = fits_ ? fits_->Fit(k, patterns, p_.p_min, p_.min_noise, p_.fit_tolerance)
                   : FitProbabilities(k, patterns, p_.p_min, p_.min_noise, p_.fit_tolerance);
    fit_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (int id : set) ev.literals += static_cast<int>(literals_[static_cast<size_t>(id)].size());
    ev.objective = ev.fit.log_likelihood - p_.alpha * ev.literals;
    return ev;
  }

  const std::vector<Literal>& literals(int id) const { return literals_[static_cast<size_t>(id)]; }
  double fit_seconds() const { return fit_seconds_; }

 private:
  using Column = std::vector<bool>;
  const Rule& rule_;
  const Dataset& data_;
  const std::vector<CoveredExperience>& covered_;
  const OutcomeParameters& p_;
  FitCache* fits_;
  std::vector<std::vector<Literal>> literals_;
  std::vector<Column> columns_;
  std::map<std::vector<Literal>, int> index_;
  mutable double fit_seconds_ = 0;
};

}  // namespace

const FitResult& FitCache::Fit(int k, const std::vector<ExplanationPattern>& patterns, double p_min, double min_noise,
                               double tolerance) {
  // The key: k, then per pattern its weight's bits, its size and its outcomes (k <= 64).
  key_.clear();
  key_.push_back(static_cast<char>(k));
  for (const ExplanationPattern& g : patterns) {
    char bits[sizeof(double)];
    std::memcpy(bits, &g.weight, sizeof(double));
    key_.append(bits, sizeof(double));
    key_.push_back(static_cast<char>(g.outcomes.size()));
    for (int o : g.outcomes) key_.push_back(static_cast<char>(o));
  }
  if (auto it = fits_.find(key_); it != fits_.end()) {
    ++hits_;
    return it->second;
  }
  if (fits_.size() >= capacity_) fits_.clear();
  return fits_.emplace(key_, FitProbabilities(k, patterns, p_min, min_noise, tolerance)).first->second;
}

bool VariabilisedChange(const Rule& rule, const PreparedExperience& e, const Binding& b, std::vector<Literal>* out) {
  // Inverse binding: local object -> the lowest variable bound to it.
  std::vector<int> var_of_object(static_cast<size_t>(e.pre.num_objects()), -1);
  for (int v = kMaxVariables - 1; v >= 0; --v) {
    const int local = b.object[static_cast<size_t>(v)];
    if (local >= 0) var_of_object[static_cast<size_t>(local)] = v;
  }
  out->clear();
  Literal l;
  for (const GroundAtom& a : e.change.added) {
    if (!Variabilise(a, e.pre, var_of_object, &l)) return false;
    l.relation = Relation::kTrue;
    l.value = 0;
    out->push_back(l);
  }
  for (const GroundAtom& a : e.change.deleted) {
    if (!Variabilise(a, e.pre, var_of_object, &l)) return false;
    l.relation = Relation::kFalse;
    l.value = 0;
    out->push_back(l);
  }
  for (const auto& vc : e.change.values) {
    if (!vc.has_after) return false;  // a value that disappears cannot be an outcome
    if (!Variabilise(vc.atom, e.pre, var_of_object, &l)) return false;
    if (vc.had_before && HasAnyValueLiteral(rule, l)) {
      l.relation = Relation::kIncrement;
      l.value = vc.after - vc.before;
    } else {
      l.relation = Relation::kEqual;
      l.value = vc.after;
    }
    out->push_back(l);
  }
  CanonicalizeLiterals(*out);
  return true;
}

OutcomeModel LearnOutcomes(const Rule& rule, const Dataset& data, const std::vector<CoveredExperience>& covered,
                           const OutcomeParameters& p, FitCache* fits) {
  OutcomeSearch search(rule, data, covered, p, fits);
  // Candidate change sets, with the weight of the experiences that produced them.
  std::vector<std::pair<std::vector<Literal>, double>> proposals;
  std::map<std::vector<Literal>, size_t> proposal_index;
  std::vector<Literal> change;
  for (const CoveredExperience& c : covered) {
    const PreparedExperience& e = data.at(c.index);
    if (!VariabilisedChange(rule, e, c.binding, &change)) continue;
    auto [it, inserted] = proposal_index.emplace(change, proposals.size());
    if (inserted) proposals.push_back({change, 0.0});
    proposals[it->second].second += e.weight;
  }
  const size_t max_candidates = static_cast<size_t>(std::clamp(p.max_candidates, 1, 64));  // masks are 64 bits
  if (proposals.size() > max_candidates) {
    std::stable_sort(proposals.begin(), proposals.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
    proposals.resize(max_candidates);
  }
  std::vector<int> current;
  for (const auto& [literals, weight] : proposals) current.push_back(search.Candidate(literals));

  OutcomeModel model;
  auto best = search.Evaluate(current);
  // Greedy best-improvement over merges and removals.
  while (true) {
    std::vector<int> best_set;
    OutcomeSearch::Evaluation best_eval;
    bool found = false;
    bool best_is_merge = false;
    auto consider = [&](std::vector<int> set, bool is_merge) {
      OutcomeSearch::Evaluation ev = search.Evaluate(set);
      if (ev.objective > best.objective + 1e-12 && (!found || ev.objective > best_eval.objective)) {
        best_set = std::move(set);
        best_eval = std::move(ev);
        best_is_merge = is_merge;
        found = true;
      }
    };
    for (size_t i = 0; i < current.size(); ++i) {
      for (size_t j = i + 1; j < current.size(); ++j) {
        const auto& a = search.literals(current[i]);
        const auto& b = search.literals(current[j]);
        if (Contradict(a, b)) continue;
        const int merged = search.Candidate(Union(a, b));
        std::vector<int> set;
        for (size_t k = 0; k < current.size(); ++k) {
          if (k != i && k != j && current[k] != merged) set.push_back(current[k]);
        }
        set.push_back(merged);
        consider(std::move(set), true);
      }
    }
    for (size_t i = 0; i < current.size(); ++i) {
      std::vector<int> set = current;
      set.erase(set.begin() + static_cast<long>(i));
      consider(std::move(set), false);
    }
    if (!found) break;
    current = std::move(best_set);
    best = std::move(best_eval);
    (best_is_merge ? model.merges : model.removals) += 1;
  }

  // Outcomes by decreasing probability; drop those the fit gave nothing.
  std::vector<size_t> order(current.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return best.fit.probabilities[a] > best.fit.probabilities[b];
  });
  for (size_t j : order) {
    const double pr = best.fit.probabilities[j];
    if (pr <= 0) continue;
    model.outcomes.push_back({search.literals(current[j]), pr});
    model.literals += static_cast<int>(search.literals(current[j]).size());
  }
  model.noise = best.fit.noise;
  model.fit_seconds = search.fit_seconds();
  model.log_likelihood = best.fit.log_likelihood;
  return model;
}

}  // namespace rulelab::learn
