// Experience reduction (the thesis, §4.2; docs/design.md §3.5–3.6): storing equal experiences once,
// with a count.
//
//  - exact: (pre, action, post) identical;
//  - abstract: equal under a bijective renaming of objects that maps each action argument to
//    the same argument position. Decided by a canonical form: the experience becomes a
//    coloured graph (objects coloured by their action positions; one vertex per primitive
//    atom of pre and of post, coloured by phase, symbol and value, joined to its arguments
//    through position vertices) and nauty (McKay & Piperno) computes its canonical labelling.
//    Two experiences have the same canonical form exactly when they are isomorphic, unlike
//    the thesis's comparison of per-object relation multisets, which is not a bijection test.
//
// The rule-set score is invariant under such renamings (rules name variables, not objects),
// so with counts kept as weights the score over the reduced set equals the score over all
// experiences.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>

#include "engine/learn/parameters.h"
#include "engine/logic/state.h"

namespace rulelab::learn {

// A byte string that two experiences share iff they are identical (weights ignored).
std::string ExactKey(const Experience& e);
// A byte string that two experiences share iff they are isomorphic as described above.
std::string CanonicalKey(const Vocabulary& v, const Experience& e);

// Finds the stored representative of an experience under a reduction.
class ExperienceIndex {
 public:
  explicit ExperienceIndex(Reduction r) : reduction_(r) {}
  Reduction reduction() const { return reduction_; }
  // The index of the stored experience equivalent to `e`, if any (never under kNone).
  std::optional<size_t> Find(const Vocabulary& v, const Experience& e);
  // Records the experience of the last Find (which found nothing) as stored at `index`.
  void InsertLastFound(size_t index);

 private:
  Reduction reduction_;
  std::unordered_map<std::string, size_t> exact_;      // exact keys, also under kAbstract
  std::unordered_map<std::string, size_t> canonical_;  // canonical keys (kAbstract)
  std::string pending_exact_, pending_canonical_;
};

}  // namespace rulelab::learn
