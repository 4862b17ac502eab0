#include "engine/learn/experience_store.h"

namespace rulelab::learn {

ExperienceStore::ExperienceStore(const Vocabulary& vocabulary, Reduction reduction)
    : vocabulary_(&vocabulary), data_(std::make_unique<Dataset>(vocabulary)), index_(reduction) {}

Result<ExperienceStore::Placement> ExperienceStore::Add(const Experience& experience, bool weighted) {
  Experience e = experience;
  e.UnifyObjects();
  if (auto found = index_.Find(*vocabulary_, e)) {
    if (!weighted) return Placement{*found, false, false};
    data_->AddWeight(*found, e.weight);
    stored_[*found].weight += e.weight;
    return Placement{*found, false, true};
  }
  RULELAB_RETURN_IF_ERROR(data_->Add(e));
  index_.InsertLastFound(data_->size() - 1);
  stored_.push_back(std::move(e));
  return Placement{data_->size() - 1, true, true};
}

}  // namespace rulelab::learn
