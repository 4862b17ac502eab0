// Enumerating argument tuples: every tuple of `arity` indices in [0, n), with repetition,
// in lexicographic order (which is also the order of dense table offsets).
#pragma once

#include <array>
#include <cassert>

namespace rulelab {

inline constexpr int kMaxTupleArity = 8;

// Calls f(const int* idx) for each tuple; the arity-0 tuple is visited once, and nothing is
// visited when n == 0 < arity.
template <class F>
void ForEachTuple(int n, int arity, F&& f) {
  assert(arity >= 0 && arity <= kMaxTupleArity);
  std::array<int, kMaxTupleArity> idx{};
  if (arity > 0 && n <= 0) return;
  while (true) {
    f(static_cast<const int*>(idx.data()));
    int i = arity - 1;
    while (i >= 0 && ++idx[static_cast<size_t>(i)] == n) idx[static_cast<size_t>(i--)] = 0;
    if (i < 0) return;
  }
}

}  // namespace rulelab
