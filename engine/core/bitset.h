// A growable bitset over 64-bit words: rule coverage over experiences, predicate tables.
#pragma once

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rulelab {

class Bitset {
 public:
  Bitset() = default;
  explicit Bitset(size_t size) : words_((size + 63) / 64, 0), size_(size) {}

  size_t size() const { return size_; }
  void Resize(size_t size) {
    words_.resize((size + 63) / 64, 0);
    size_ = size;
    ClearTail();
  }

  bool Test(size_t i) const { return (words_[i >> 6] >> (i & 63)) & 1u; }
  void Set(size_t i) { words_[i >> 6] |= uint64_t{1} << (i & 63); }
  void Reset(size_t i) { words_[i >> 6] &= ~(uint64_t{1} << (i & 63)); }
  void Assign(size_t i, bool v) { v ? Set(i) : Reset(i); }
  void Clear() {
    for (auto& w : words_) w = 0;
  }

  size_t Count() const {
    size_t n = 0;
    for (uint64_t w : words_) n += static_cast<size_t>(std::popcount(w));
    return n;
  }
  bool Any() const {
    for (uint64_t w : words_) {
      if (w) return true;
    }
    return false;
  }
  bool None() const { return !Any(); }

  // REQUIRES for the binary operations: other.size() == size().
  Bitset& operator|=(const Bitset& o) {
    for (size_t i = 0; i < words_.size(); ++i) words_[i] |= o.words_[i];
    return *this;
  }
  Bitset& operator&=(const Bitset& o) {
    for (size_t i = 0; i < words_.size(); ++i) words_[i] &= o.words_[i];
    return *this;
  }
  // this &= ~o
  Bitset& AndNot(const Bitset& o) {
    for (size_t i = 0; i < words_.size(); ++i) words_[i] &= ~o.words_[i];
    return *this;
  }
  // Sizes may differ: bits beyond the shorter set count as 0.
  bool Intersects(const Bitset& o) const {
    const size_t n = std::min(words_.size(), o.words_.size());
    for (size_t i = 0; i < n; ++i) {
      if (words_[i] & o.words_[i]) return true;
    }
    return false;
  }

  // Calls f(i) for every set bit i in increasing order.
  template <class F>
  void ForEach(F&& f) const {
    for (size_t wi = 0; wi < words_.size(); ++wi) {
      uint64_t w = words_[wi];
      while (w) {
        const int b = std::countr_zero(w);
        f(wi * 64 + static_cast<size_t>(b));
        w &= w - 1;
      }
    }
  }

  // Calls f(i) for every set bit i in [begin, end), in increasing order; f returns false to stop.
  template <class F>
  void ForEachInRange(size_t begin, size_t end, F&& f) const {
    if (begin >= end) return;
    size_t wi = begin >> 6;
    uint64_t w = words_[wi] & (~uint64_t{0} << (begin & 63));
    const size_t last = (end - 1) >> 6;
    while (true) {
      if (wi == last && ((end & 63) != 0)) w &= (uint64_t{1} << (end & 63)) - 1;
      while (w) {
        const size_t i = wi * 64 + static_cast<size_t>(std::countr_zero(w));
        if (!f(i)) return;
        w &= w - 1;
      }
      if (wi == last) return;
      w = words_[++wi];
    }
  }

  bool operator==(const Bitset& o) const = default;

  const std::vector<uint64_t>& words() const { return words_; }

 private:
  void ClearTail() {
    if (size_ % 64 != 0 && !words_.empty()) words_.back() &= (uint64_t{1} << (size_ % 64)) - 1;
  }
  std::vector<uint64_t> words_;
  size_t size_ = 0;
};

}  // namespace rulelab
