#include "engine/learn/learner.h"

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

Learner::Learner(const Vocabulary& vocabulary, LearnerParameters parameters)
    : vocabulary_(&vocabulary),
      parameters_(std::move(parameters)),
      rng_(parameters_.seed),
      data_(std::make_unique<Dataset>(vocabulary)),
      evaluator_(std::make_unique<RuleEvaluator>(*data_, OutcomeParametersOf(parameters_), &profile_)) {}

Learner::~Learner() = default;

Status Learner::Fit(const std::vector<Experience>& experiences) {
  auto data = std::make_unique<Dataset>(*vocabulary_);
  for (size_t i = 0; i < experiences.size(); ++i) {
    if (Status s = data->Add(experiences[i]); !s.ok()) return s.error().WithContext("experience " + std::to_string(i));
  }
  // Nothing is replaced until the new data is known to be good.
  hypothesis_ = Hypothesis();
  evaluator_.reset();
  data_ = std::move(data);
  evaluator_ = std::make_unique<RuleEvaluator>(*data_, OutcomeParametersOf(parameters_), &profile_);
  rng_.Seed(parameters_.seed);
  Search(true);
  return Status::Ok();
}

void Learner::Search(bool from_scratch) {
  const auto t0 = Clock::now();
  profile_ = PhaseProfile();
  statistics_ = LearnStatistics();
  statistics_.search = search_.MakeStatistics();
  SearchContext ctx{*data_, *evaluator_, parameters_.score, parameters_.operators};
  Hypothesis start = from_scratch ? Hypothesis() : hypothesis_;
  hypothesis_ = search_.Run(ctx, std::move(start), parameters_.search, rng_, &statistics_.search);
  evaluator_->Trim(parameters_.max_cached_rules);
  statistics_.phases = profile_;
  statistics_.seconds = SecondsSince(t0);
}

RuleSet Learner::rules() const { return hypothesis_.ToRuleSet(*data_); }

double Learner::score() const { return hypothesis_.Score(*data_, parameters_.score); }

size_t Learner::num_experiences() const { return data_->size(); }

}  // namespace rulelab::learn
