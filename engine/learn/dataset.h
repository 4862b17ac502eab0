// The learner's experience set: prepared experiences with weights, indexed by action symbol.
//
// Experiences are appended and never change, except that a reduction may raise an
// experience's weight (a duplicate arrived). epoch() counts weight changes and a log records
// which experience each one touched, so that a cached outcome fit refits only when an
// experience it covers changed weight; cached coverage stays valid (pre-states never change).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/core/bitset.h"
#include "engine/core/result.h"
#include "engine/logic/score.h"

namespace rulelab::learn {

class Dataset {
 public:
  // REQUIRES: the vocabulary outlives the dataset.
  explicit Dataset(const Vocabulary& vocabulary) : vocabulary_(&vocabulary) {}

  const Vocabulary& vocabulary() const { return *vocabulary_; }
  size_t size() const { return experiences_.size(); }
  const PreparedExperience& at(size_t i) const { return experiences_[i]; }
  double weight(size_t i) const { return experiences_[i].weight; }

  // Appends an experience (its weight taken from it). Fails if a state is too large.
  Status Add(const Experience& e);
  Status Add(PreparedExperience e);
  // Adds `w` to experience i's weight.
  void AddWeight(size_t i, double w);

  // Indices of the experiences of action symbol `a`, ascending.
  const std::vector<uint32_t>& WithAction(SymbolId a) const;

  // The distinct values function symbol `f` takes in any pre- or post-state, ascending
  // (the constants the function operators try).
  const std::vector<double>& SeenValues(SymbolId f) const;

  // Whether some experience in `coverage` changed weight after `epoch`.
  bool WeightsChangedSince(uint64_t epoch, const Bitset& coverage) const;

  double total_weight() const { return total_weight_; }
  double changed_weight() const { return changed_weight_; }
  uint64_t epoch() const { return epoch_; }

 private:
  const Vocabulary* vocabulary_;
  std::vector<PreparedExperience> experiences_;
  std::vector<std::vector<uint32_t>> by_action_;  // indexed by SymbolId
  std::vector<std::vector<double>> seen_values_;  // indexed by SymbolId
  double total_weight_ = 0;
  double changed_weight_ = 0;
  uint64_t epoch_ = 0;
  // The experiences of the last weight changes: weight_log_[k] changed at epoch
  // log_start_ + k + 1. Bounded: an evaluation older than the log is refitted, which is safe
  // (a fit is a function of its data) and keeps memory flat over long runs.
  static constexpr size_t kWeightLogWindow = 4096;
  std::vector<uint32_t> weight_log_;
  uint64_t log_start_ = 0;
};

}  // namespace rulelab::learn
