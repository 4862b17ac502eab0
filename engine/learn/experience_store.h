// The learner's experiences as stored: the one place where an experience is stored, for Fit,
// Update and Restore alike (learner.cpp).
//
// An experience has its objects unified first (so that equal experiences are equal values),
// then the reduction (reduction.h; the thesis, §4.2) looks for a stored duplicate: one adds
// its weight to the stored experience (weighted) or is dropped (unweighted, the thesis's
// variant); anything else is appended. The store keeps the Dataset the search scores and the
// experiences as given, with their summed weights, which the learner saves.
//
// Internal to engine/learn. Not thread-safe.
#pragma once

#include <memory>
#include <vector>

#include "engine/core/result.h"
#include "engine/learn/dataset.h"
#include "engine/learn/reduction.h"

namespace rulelab::learn {

class ExperienceStore {
 public:
  // REQUIRES: the vocabulary outlives the store.
  ExperienceStore(const Vocabulary& vocabulary, Reduction reduction);

  // Where an experience went.
  struct Placement {
    size_t index = 0;           // the stored experience it is or duplicates
    bool is_new = false;        // appended: no stored experience is its duplicate
    bool data_changed = false;  // appended or weight added (a dropped duplicate changes nothing)
  };
  // Stores `e` as described above. On an error (the experience does not fit the vocabulary)
  // nothing changes.
  Result<Placement> Add(const Experience& e, bool weighted);

  // The prepared experiences with their weights. The object stays where it is when the store
  // is moved, so an evaluator may hold on to it.
  const Dataset& data() const { return *data_; }
  size_t size() const { return stored_.size(); }
  // The experiences as stored (objects unified, weights summed), in storage order.
  const std::vector<Experience>& experiences() const { return stored_; }

 private:
  const Vocabulary* vocabulary_;
  std::unique_ptr<Dataset> data_;
  ExperienceIndex index_;
  std::vector<Experience> stored_;
};

}  // namespace rulelab::learn
