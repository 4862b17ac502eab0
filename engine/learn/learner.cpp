#include "engine/learn/learner.h"

#include <cmath>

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

}  // namespace

std::string SettingName(LearningMode mode, Reduction reduction) {
  std::string s = mode == LearningMode::kBatch ? "batch" : "incremental";
  if (reduction != Reduction::kNone) s += std::string("+") + ReductionName(reduction);
  return s;
}

std::optional<std::pair<LearningMode, Reduction>> ParseSetting(const std::string& name) {
  for (LearningMode m : {LearningMode::kBatch, LearningMode::kIncremental}) {
    for (Reduction r : {Reduction::kNone, Reduction::kExact, Reduction::kAbstract}) {
      if (SettingName(m, r) == name) return std::pair{m, r};
    }
  }
  return std::nullopt;
}

std::vector<std::string> AllSettingNames() {
  return {"batch", "incremental", "batch+exact", "batch+abstract", "incremental+exact", "incremental+abstract"};
}

Learner::Learner(const Vocabulary& vocabulary, LearnerParameters parameters)
    : vocabulary_(&vocabulary),
      parameters_(std::move(parameters)),
      rng_(parameters_.seed),
      data_(std::make_unique<Dataset>(vocabulary)),
      evaluator_(std::make_unique<RuleEvaluator>(*data_, OutcomeParametersOf(parameters_), &profile_)),
      multistart_(std::make_unique<MultiStartSearch>(*data_, OutcomeParametersOf(parameters_), parameters_.multistart)),
      index_(parameters_.reduction) {}

Learner::~Learner() = default;

void Learner::BeginStatistics() {
  profile_ = PhaseProfile();
  statistics_ = LearnStatistics();
  statistics_.search = search_.MakeStatistics();
}

void Learner::EndStatistics(Clock::time_point t0) {
  statistics_.phases = profile_;
  statistics_.seconds = SecondsSince(t0);
}

Hypothesis Learner::SearchFrom(Hypothesis start, const std::vector<uint32_t>* focus) {
  SearchContext ctx{*data_, *evaluator_, parameters_.score, parameters_.operators, focus};
  // A focused search, after nearly every new experience, keeps to the first tier of operators;
  // the second tier's dearer neighbourhoods wait for the periodic full searches (search.h).
  SearchParameters p = parameters_.search;
  if (focus) p.max_tier = 1;
  return search_.Run(ctx, std::move(start), p, rng_, &statistics_.search);
}

Hypothesis Learner::SearchFromScratch() {
  SearchContext ctx{*data_, *evaluator_, parameters_.score, parameters_.operators, nullptr};
  return multistart_->Run(ctx, search_, parameters_.search, rng_, parameters_.seed, &statistics_.search, &profile_);
}

Status Learner::Fit(const std::vector<Experience>& experiences) {
  const auto t0 = Clock::now();
  // Build the new store aside, so that a bad experience leaves the learner as it was.
  auto data = std::make_unique<Dataset>(*vocabulary_);
  ExperienceIndex index(parameters_.reduction);
  std::vector<Experience> stored;
  for (size_t i = 0; i < experiences.size(); ++i) {
    Experience e = experiences[i];
    e.UnifyObjects();
    if (auto found = index.Find(*vocabulary_, e)) {
      if (parameters_.weighted) {
        data->AddWeight(*found, e.weight);
        stored[*found].weight += e.weight;
      }
      continue;
    }
    if (Status s = data->Add(e); !s.ok()) return s.error().WithContext("experience " + std::to_string(i));
    index.InsertLastFound(data->size() - 1);
    stored.push_back(std::move(e));
  }
  hypothesis_ = Hypothesis();
  multistart_.reset();
  evaluator_.reset();
  data_ = std::move(data);
  index_ = std::move(index);
  stored_ = std::move(stored);
  seen_ = experiences.size();
  updates_ = 0;
  searches_ = 0;
  last_restart_size_ = data_->size();
  evaluator_ = std::make_unique<RuleEvaluator>(*data_, OutcomeParametersOf(parameters_), &profile_);
  multistart_ = std::make_unique<MultiStartSearch>(*data_, OutcomeParametersOf(parameters_), parameters_.multistart);
  BeginStatistics();
  rng_.Seed(parameters_.seed);
  hypothesis_ = SearchFromScratch();
  statistics_.searched_from_scratch = true;
  evaluator_->Trim(parameters_.max_cached_rules);
  multistart_->Trim(parameters_.max_cached_rules);
  EndStatistics(t0);
  return Status::Ok();
}

Result<Learner::Stored> Learner::Store(const Experience& experience) {
  Experience e = experience;
  e.UnifyObjects();
  if (auto found = index_.Find(*vocabulary_, e)) {
    if (!parameters_.weighted) return Stored{*found, false, false};
    data_->AddWeight(*found, e.weight);
    stored_[*found].weight += e.weight;
    return Stored{*found, false, true};
  }
  RULELAB_RETURN_IF_ERROR(data_->Add(e));
  index_.InsertLastFound(data_->size() - 1);
  stored_.push_back(std::move(e));
  return Stored{data_->size() - 1, true, true};
}

bool Learner::ExplainedByOutcome(size_t index) const {
  const RuleEvaluation* covering = nullptr;
  size_t position = 0;
  for (const EvaluationPtr& r : hypothesis_.rules()) {
    if (index >= r->coverage.size() || !r->coverage.Test(index)) continue;
    if (covering) return false;  // two rules: the default rule takes it
    covering = r.get();
    for (position = 0; r->covered[position].index != index; ++position) {
    }
  }
  return covering && !covering->noise_only[position];
}

Status Learner::Update(const Experience& experience) {
  const auto t0 = Clock::now();
  RULELAB_ASSIGN_OR_RETURN(Stored stored, Store(experience));
  ++seen_;
  ++updates_;
  BeginStatistics();
  Relearn(stored);
  evaluator_->Trim(parameters_.max_cached_rules);
  multistart_->Trim(parameters_.max_cached_rules);
  EndStatistics(t0);
  return Status::Ok();
}

void Learner::Relearn(const Stored& stored) {
  if (parameters_.mode == LearningMode::kBatch) {
    // From scratch, reseeded: the result is a function of the data alone, so when a dropped
    // duplicate left the data as it was, the rules stay as they are.
    if (!stored.data_changed && updates_ > 1) return;
    rng_.Seed(parameters_.seed);
    hypothesis_ = SearchFromScratch();
    statistics_.searched_from_scratch = true;
    return;
  }
  if (!stored.data_changed) return;
  // Incremental: bring the rules up to date with the new data, then search from them when
  // the experience tells something the rules do not already say.
  std::vector<EvaluationPtr> refreshed;
  for (const EvaluationPtr& r : hypothesis_.rules()) {
    if (EvaluationPtr fresh = evaluator_->Refresh(r)) {
      if (!fresh->covered.empty()) refreshed.push_back(fresh);
    }
  }
  hypothesis_ = Hypothesis(std::move(refreshed));
  const double count = data_->weight(stored.index);
  const bool power_of_two = std::exp2(std::round(std::log2(count))) == count;
  if (stored.is_new || (power_of_two && !ExplainedByOutcome(stored.index))) {
    const std::vector<uint32_t> focus = {static_cast<uint32_t>(stored.index)};
    hypothesis_ = SearchFrom(std::move(hypothesis_), &focus);
    ++searches_;
    const int interval = parameters_.incremental.full_search_interval;
    if (interval > 0 && searches_ % static_cast<uint64_t>(interval) == 0) {
      hypothesis_ = SearchFrom(std::move(hypothesis_), nullptr);
    }
  }
  const IncrementalParameters& inc = parameters_.incremental;
  if (inc.restart_on_doubling && seen_ >= inc.min_restart_size &&
      static_cast<double>(seen_) >= inc.restart_growth * static_cast<double>(std::max<size_t>(last_restart_size_, 1))) {
    last_restart_size_ = seen_;
    Hypothesis fresh = SearchFromScratch();
    statistics_.searched_from_scratch = true;
    if (fresh.Score(*data_, parameters_.score) > hypothesis_.Score(*data_, parameters_.score)) {
      hypothesis_ = std::move(fresh);
    }
  }
}

LearnerState Learner::Save() const {
  LearnerState s;
  s.parameters = parameters_;
  s.experiences = stored_;
  s.experiences_seen = seen_;
  s.updates = updates_;
  s.searches = searches_;
  s.last_restart_size = last_restart_size_;
  for (const EvaluationPtr& r : hypothesis_.rules()) s.rules.push_back(r->rule);
  s.rng = rng_.state();
  return s;
}

Result<std::unique_ptr<Learner>> Learner::Restore(const Vocabulary& vocabulary, const LearnerState& state) {
  auto learner = std::make_unique<Learner>(vocabulary, state.parameters);
  for (size_t i = 0; i < state.experiences.size(); ++i) {
    Experience e = state.experiences[i];
    e.UnifyObjects();
    if (!(e.weight > 0)) return Error::InvalidArgument("experience " + std::to_string(i) + ": weight must be positive");
    if (learner->index_.Find(vocabulary, e)) {
      return Error::InvalidArgument("experience " + std::to_string(i) + " duplicates an earlier one under " +
                                    ReductionName(state.parameters.reduction) + " reduction");
    }
    if (Status s = learner->data_->Add(e); !s.ok()) return s.error().WithContext("experience " + std::to_string(i));
    learner->index_.InsertLastFound(learner->data_->size() - 1);
    learner->stored_.push_back(std::move(e));
  }
  std::vector<EvaluationPtr> rules;
  for (size_t i = 0; i < state.rules.size(); ++i) {
    if (Status s = ValidateRule(vocabulary, state.rules[i]); !s.ok()) {
      return s.error().WithContext("rule " + std::to_string(i + 1));
    }
    EvaluationPtr ev = learner->evaluator_->Evaluate(state.rules[i]);
    if (!ev) return Error::InvalidArgument("rule " + std::to_string(i + 1) + " covers no stored experience");
    rules.push_back(ev);
  }
  learner->hypothesis_ = Hypothesis(std::move(rules));
  learner->seen_ = state.experiences_seen;
  learner->updates_ = state.updates;
  learner->searches_ = state.searches;
  learner->last_restart_size_ = state.last_restart_size;
  learner->rng_.SetState(state.rng);
  return learner;
}

RuleSet Learner::rules() const { return hypothesis_.ToRuleSet(*data_); }

double Learner::score() const { return hypothesis_.Score(*data_, parameters_.score); }

}  // namespace rulelab::learn
