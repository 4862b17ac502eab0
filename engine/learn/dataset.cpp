#include "engine/learn/dataset.h"

#include <algorithm>

namespace rulelab::learn {

namespace {
const std::vector<uint32_t> kNoExperiences;
const std::vector<double> kNoValues;

void InsertSorted(std::vector<double>& values, double v) {
  auto it = std::lower_bound(values.begin(), values.end(), v);
  if (it == values.end() || *it != v) values.insert(it, v);
}
}  // namespace

Status Dataset::Add(const Experience& e) {
  RULELAB_ASSIGN_OR_RETURN(PreparedExperience p, Prepare(*vocabulary_, e));
  return Add(std::move(p));
}

Status Dataset::Add(PreparedExperience e) {
  const auto index = static_cast<uint32_t>(experiences_.size());
  if (by_action_.size() < vocabulary_->size()) by_action_.resize(vocabulary_->size());
  if (seen_values_.size() < vocabulary_->size()) seen_values_.resize(vocabulary_->size());
  by_action_[e.action.symbol].push_back(index);
  for (size_t s = 0; s < vocabulary_->size(); ++s) {
    const Symbol& sym = vocabulary_->at(static_cast<SymbolId>(s));
    if (!sym.is_function()) continue;
    for (const Facts* f : {&e.pre, &e.post}) {
      for (const FunctionValue& fv : f->Values(static_cast<SymbolId>(s))) InsertSorted(seen_values_[s], fv.value);
    }
  }
  total_weight_ += e.weight;
  if (e.changed()) changed_weight_ += e.weight;
  experiences_.push_back(std::move(e));
  return Status::Ok();
}

void Dataset::AddWeight(size_t i, double w) {
  experiences_[i].weight += w;
  total_weight_ += w;
  if (experiences_[i].changed()) changed_weight_ += w;
  ++epoch_;
  weight_log_.push_back(static_cast<uint32_t>(i));
  if (weight_log_.size() > 2 * kWeightLogWindow) {
    weight_log_.erase(weight_log_.begin(), weight_log_.end() - static_cast<long>(kWeightLogWindow));
    log_start_ = epoch_ - kWeightLogWindow;
  }
}

bool Dataset::WeightsChangedSince(uint64_t epoch, const Bitset& coverage) const {
  if (epoch < log_start_) return true;  // older than the log: assume so
  for (uint64_t k = epoch; k < epoch_; ++k) {
    const uint32_t i = weight_log_[static_cast<size_t>(k - log_start_)];
    if (i < coverage.size() && coverage.Test(i)) return true;
  }
  return false;
}

const std::vector<uint32_t>& Dataset::WithAction(SymbolId a) const {
  return a < by_action_.size() ? by_action_[a] : kNoExperiences;
}

const std::vector<double>& Dataset::SeenValues(SymbolId f) const {
  return f < seen_values_.size() ? seen_values_[f] : kNoValues;
}

}  // namespace rulelab::learn
