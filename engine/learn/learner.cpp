#include "engine/learn/learner.h"

#include <cmath>

#include "engine/learn/evaluator.h"
#include "engine/learn/experience_store.h"
#include "engine/learn/hypothesis.h"
#include "engine/learn/multistart.h"
#include "engine/learn/search.h"

namespace rulelab::learn {

namespace {

OutcomeParameters OutcomeParametersOf(const LearnerParameters& p) {
  OutcomeParameters op;
  op.alpha = p.score.alpha;
  op.p_min = p.score.p_min;
  op.fit_tolerance = p.fit_tolerance;
  op.min_noise = p.min_noise;
  return op;
}

// Whether rule `r` is structurally in `old`: same action, context and outcome changes.
bool StructurallyIn(const Rule& r, const RuleSet& old) {
  for (const Rule& o : old.rules) {
    if (o.action != r.action || o.context != r.context || o.outcomes.size() != r.outcomes.size()) continue;
    bool same = true;
    for (size_t k = 0; k < o.outcomes.size() && same; ++k) same = o.outcomes[k].changes == r.outcomes[k].changes;
    if (same) return true;
  }
  return false;
}

}  // namespace

struct Learner::Impl {
  Impl(const Vocabulary& v, LearnerParameters p)
      : vocabulary(&v),
        parameters(std::move(p)),
        rng(parameters.seed),
        store(v, parameters.reduction),
        evaluator(std::make_unique<RuleEvaluator>(store.data(), OutcomeParametersOf(parameters), &profile)),
        multistart(MakeMultiStart()) {
    blank_statistics.search = search.MakeStatistics();
    Report();
  }

  std::unique_ptr<MultiStartSearch> MakeMultiStart() const {
    return std::make_unique<MultiStartSearch>(store.data(), OutcomeParametersOf(parameters), parameters.multistart);
  }
  void BeginStatistics();
  Hypothesis SearchFrom(Hypothesis start, const std::vector<uint32_t>* focus);
  // The search from the default rule alone: the best of several starts (multistart.h).
  Hypothesis SearchFromScratch();
  // Batch learning (the thesis's Algorithm 2): the search from the default rule alone, with
  // the generator reseeded, so that the rules are a function of the data.
  void RelearnFromScratch();
  bool ExplainedByOutcome(size_t index) const;
  void Relearn(const ExperienceStore::Placement& placed);
  // Brings `report` up to date with the hypothesis, the store and the call's statistics;
  // the rules that were not in the report's previous rules are the changed ones.
  void Report();
  // The end of every Fit and Update: the cache trimmed, the call's statistics closed (it
  // began at t0), the report brought up to date.
  const LearnReport& Finish(Clock::time_point t0);

  const Vocabulary* vocabulary;
  LearnerParameters parameters;
  Rng rng;
  ExperienceStore store;
  PhaseProfile profile;  // the evaluator adds to it
  std::unique_ptr<RuleEvaluator> evaluator;
  std::unique_ptr<MultiStartSearch> multistart;  // refers to the store's data, as the evaluator
  RuleSearch search;
  // Statistics before a call: the operators named, nothing counted. Copied over `statistics`
  // at the start of each call, which reuses its storage (no update allocates the names).
  LearnStatistics blank_statistics;
  Hypothesis hypothesis;
  LearnStatistics statistics;
  LearnReport report;
  uint64_t seen = 0;  // experiences, before reduction
  uint64_t updates = 0;
  uint64_t searches = 0;
  size_t last_restart_size = 0;
};

void Learner::Impl::BeginStatistics() {
  profile = PhaseProfile();
  statistics = blank_statistics;
}

const LearnReport& Learner::Impl::Finish(Clock::time_point t0) {
  evaluator->Trim(parameters.max_cached_rules);
  multistart->Trim(parameters.max_cached_rules);
  statistics.phases = profile;
  statistics.seconds = SecondsSince(t0);
  Report();
  return report;
}

void Learner::Impl::Report() {
  report.changed_rules.clear();
  for (size_t i = 0; i < hypothesis.size(); ++i) {
    if (!StructurallyIn(hypothesis.rules()[i]->rule, report.rules)) report.changed_rules.push_back(static_cast<int>(i));
  }
  hypothesis.ToRuleSet(store.data(), report.rules);
  report.score = hypothesis.Score(store.data(), parameters.score);
  int penalty = 0;
  report.covered.clear();
  for (const EvaluationPtr& r : hypothesis.rules()) {
    penalty += r->penalty;
    double weight = 0;
    for (const auto& c : r->covered) weight += store.data().weight(c.index);
    report.covered.push_back(weight);
  }
  report.penalty = parameters.score.alpha * penalty;
  report.log_likelihood = report.score + report.penalty;
  report.experiences_seen = seen;
  report.experiences_stored = store.size();
  report.statistics = statistics;
}

Hypothesis Learner::Impl::SearchFrom(Hypothesis start, const std::vector<uint32_t>* focus) {
  SearchContext ctx{store.data(), *evaluator, parameters.score, parameters.operators, focus};
  // A focused search, after nearly every new experience, keeps to the first tier of operators;
  // the second tier's dearer neighbourhoods wait for the periodic full searches (search.h).
  SearchParameters p = parameters.search;
  if (focus) p.max_tier = 1;
  return search.Run(ctx, std::move(start), p, rng, &statistics.search);
}

Hypothesis Learner::Impl::SearchFromScratch() {
  SearchContext ctx{store.data(), *evaluator, parameters.score, parameters.operators, nullptr};
  return multistart->Run(ctx, search, parameters.search, rng, parameters.seed, &statistics.search, &profile);
}

void Learner::Impl::RelearnFromScratch() {
  rng.Seed(parameters.seed);
  hypothesis = SearchFromScratch();
  statistics.searched_from_scratch = true;
}

// Whether stored experience `index` is covered by exactly one rule and explained by one of
// its outcomes, not only by its noise outcome.
bool Learner::Impl::ExplainedByOutcome(size_t index) const {
  const RuleEvaluation* covering = nullptr;
  size_t position = 0;
  for (const EvaluationPtr& r : hypothesis.rules()) {
    if (index >= r->coverage.size() || !r->coverage.Test(index)) continue;
    if (covering) return false;  // two rules: the default rule takes it
    covering = r.get();
    for (position = 0; r->covered[position].index != index; ++position) {
    }
  }
  return covering && !covering->noise_only[position];
}

void Learner::Impl::Relearn(const ExperienceStore::Placement& placed) {
  if (parameters.mode == LearningMode::kBatch) {
    // From scratch, reseeded: the result is a function of the data alone, so when a dropped
    // duplicate left the data as it was, the rules stay as they are.
    if (!placed.data_changed && updates > 1) return;
    RelearnFromScratch();
    return;
  }
  if (!placed.data_changed) return;
  // Incremental (the thesis's Algorithm 3 with (a)-(d) of learner.h): bring the rules up to
  // date with the new data, then search from them when the experience tells something the
  // rules do not already say.
  std::vector<EvaluationPtr> refreshed;
  for (const EvaluationPtr& r : hypothesis.rules()) {
    if (EvaluationPtr fresh = evaluator->Refresh(r)) {
      if (!fresh->covered.empty()) refreshed.push_back(fresh);
    }
  }
  hypothesis = Hypothesis(std::move(refreshed));
  const double count = store.data().weight(placed.index);
  const bool power_of_two = std::exp2(std::round(std::log2(count))) == count;
  if (placed.is_new || (power_of_two && !ExplainedByOutcome(placed.index))) {
    const std::vector<uint32_t> focus = {static_cast<uint32_t>(placed.index)};
    hypothesis = SearchFrom(std::move(hypothesis), &focus);
    ++searches;
    const int interval = parameters.incremental.full_search_interval;
    if (interval > 0 && searches % static_cast<uint64_t>(interval) == 0) {
      hypothesis = SearchFrom(std::move(hypothesis), nullptr);
    }
  }
  const IncrementalParameters& inc = parameters.incremental;
  if (inc.restart_on_doubling && seen >= inc.min_restart_size &&
      static_cast<double>(seen) >= inc.restart_growth * static_cast<double>(std::max<size_t>(last_restart_size, 1))) {
    last_restart_size = seen;
    Hypothesis fresh = SearchFromScratch();
    statistics.searched_from_scratch = true;
    if (fresh.Score(store.data(), parameters.score) > hypothesis.Score(store.data(), parameters.score)) {
      hypothesis = std::move(fresh);
    }
  }
}

Learner::Learner(const Vocabulary& vocabulary, LearnerParameters parameters)
    : impl_(std::make_unique<Impl>(vocabulary, std::move(parameters))) {}

Learner::~Learner() = default;

Result<LearnReport> Learner::Fit(const std::vector<Experience>& experiences) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  // Build the new store aside, so that a bad experience leaves the learner as it was.
  ExperienceStore store(*m.vocabulary, m.parameters.reduction);
  for (size_t i = 0; i < experiences.size(); ++i) {
    if (auto placed = store.Add(experiences[i], m.parameters.weighted); !placed.ok()) {
      return placed.error().WithContext("experience " + std::to_string(i));
    }
  }
  m.hypothesis = Hypothesis();
  m.multistart.reset();  // both refer to the old store's data
  m.evaluator.reset();
  m.store = std::move(store);
  m.evaluator = std::make_unique<RuleEvaluator>(m.store.data(), OutcomeParametersOf(m.parameters), &m.profile);
  m.multistart = m.MakeMultiStart();
  m.seen = experiences.size();
  m.updates = 0;
  m.searches = 0;
  m.last_restart_size = m.store.size();
  m.BeginStatistics();
  m.RelearnFromScratch();
  return m.Finish(t0);
}

Result<LearnReport> Learner::Update(const Experience& experience) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  RULELAB_ASSIGN_OR_RETURN(const ExperienceStore::Placement placed, m.store.Add(experience, m.parameters.weighted));
  ++m.seen;
  ++m.updates;
  m.BeginStatistics();
  m.Relearn(placed);
  return m.Finish(t0);
}

LearnerState Learner::Save() const {
  const Impl& m = *impl_;
  LearnerState s;
  s.parameters = m.parameters;
  s.experiences = m.store.experiences();
  s.experiences_seen = m.seen;
  s.updates = m.updates;
  s.searches = m.searches;
  s.last_restart_size = m.last_restart_size;
  for (const EvaluationPtr& r : m.hypothesis.rules()) s.rules.push_back(r->rule);
  s.rng = m.rng.state();
  return s;
}

Result<std::unique_ptr<Learner>> Learner::Restore(const Vocabulary& vocabulary, const LearnerState& state) {
  auto learner = std::make_unique<Learner>(vocabulary, state.parameters);
  Impl& m = *learner->impl_;
  for (size_t i = 0; i < state.experiences.size(); ++i) {
    const std::string where = "experience " + std::to_string(i);
    if (!(state.experiences[i].weight > 0)) return Error::InvalidArgument(where + ": weight must be positive");
    // Unweighted, so that a duplicate is found and changes nothing: a saved store has none.
    auto placed = m.store.Add(state.experiences[i], /*weighted=*/false);
    if (!placed.ok()) return placed.error().WithContext(where);
    if (!placed->is_new) {
      return Error::InvalidArgument(where + " duplicates an earlier one under " +
                                    ReductionName(state.parameters.reduction) + " reduction");
    }
  }
  std::vector<EvaluationPtr> rules;
  for (size_t i = 0; i < state.rules.size(); ++i) {
    if (Status s = ValidateRule(vocabulary, state.rules[i]); !s.ok()) {
      return s.error().WithContext("rule " + std::to_string(i + 1));
    }
    EvaluationPtr ev = m.evaluator->Evaluate(state.rules[i]);
    if (!ev) return Error::InvalidArgument("rule " + std::to_string(i + 1) + " covers no stored experience");
    rules.push_back(ev);
  }
  m.hypothesis = Hypothesis(std::move(rules));
  m.seen = state.experiences_seen;
  m.updates = state.updates;
  m.searches = state.searches;
  m.last_restart_size = state.last_restart_size;
  m.rng.SetState(state.rng);
  m.Report();
  m.report.changed_rules.clear();  // restored, not learned
  return learner;
}

const LearnerParameters& Learner::parameters() const { return impl_->parameters; }
const Vocabulary& Learner::vocabulary() const { return *impl_->vocabulary; }
const LearnReport& Learner::report() const { return impl_->report; }
const std::vector<Experience>& Learner::StoredExperiences() const { return impl_->store.experiences(); }

}  // namespace rulelab::learn
