#include "engine/logic/state.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace rulelab {

GroundAtom::GroundAtom(SymbolId s, std::initializer_list<ObjectId> a)
    : symbol(s), arity(static_cast<uint8_t>(a.size())) {
  std::copy(a.begin(), a.end(), args.begin());
}

namespace {

bool AtomLess(const FunctionValue& a, const FunctionValue& b) { return a.atom < b.atom; }

uint64_t Mix(uint64_t h, uint64_t x) {
  // splitmix64-style finaliser folded into a running hash.
  h ^= x + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  h ^= h >> 31;
  h *= 0xbf58476d1ce4e5b9ULL;
  return h;
}

uint64_t HashAtom(uint64_t h, const GroundAtom& a) {
  h = Mix(h, (uint64_t{a.symbol} << 8) | a.arity);
  for (int i = 0; i < a.arity; ++i) h = Mix(h, static_cast<uint32_t>(a.args[i]));
  return h;
}

}  // namespace

State::State(std::vector<ObjectId> objects, std::vector<GroundAtom> atoms,
             std::vector<FunctionValue> values)
    : objects_(std::move(objects)), atoms_(std::move(atoms)) {
  for (const auto& a : atoms_) AddObjectsOf(a);
  for (const auto& v : values) AddObjectsOf(v.atom);
  std::sort(objects_.begin(), objects_.end());
  objects_.erase(std::unique(objects_.begin(), objects_.end()), objects_.end());
  std::sort(atoms_.begin(), atoms_.end());
  atoms_.erase(std::unique(atoms_.begin(), atoms_.end()), atoms_.end());
  // Last value wins for a repeated atom: stable-sort, then keep the last of each run.
  std::stable_sort(values.begin(), values.end(), AtomLess);
  for (size_t i = 0; i < values.size(); ++i) {
    if (i + 1 < values.size() && values[i + 1].atom == values[i].atom) continue;
    values_.push_back(values[i]);
  }
}

void State::AddObjectsOf(const GroundAtom& atom) {
  for (int i = 0; i < atom.arity; ++i) objects_.push_back(atom.args[i]);
}

bool State::HasObject(ObjectId o) const {
  return std::binary_search(objects_.begin(), objects_.end(), o);
}

bool State::Holds(const GroundAtom& atom) const {
  return std::binary_search(atoms_.begin(), atoms_.end(), atom);
}

const double* State::Value(const GroundAtom& atom) const {
  auto it = std::lower_bound(values_.begin(), values_.end(), FunctionValue{atom, 0}, AtomLess);
  if (it == values_.end() || it->atom != atom) return nullptr;
  return &it->value;
}

void State::AddObject(ObjectId o) {
  auto it = std::lower_bound(objects_.begin(), objects_.end(), o);
  if (it == objects_.end() || *it != o) objects_.insert(it, o);
}

void State::SetAtom(const GroundAtom& atom, bool value) {
  auto it = std::lower_bound(atoms_.begin(), atoms_.end(), atom);
  const bool present = it != atoms_.end() && *it == atom;
  if (value && !present) {
    atoms_.insert(it, atom);
    for (int i = 0; i < atom.arity; ++i) AddObject(atom.args[i]);
  } else if (!value && present) {
    atoms_.erase(it);
  }
}

void State::SetValue(const GroundAtom& atom, double value) {
  auto it = std::lower_bound(values_.begin(), values_.end(), FunctionValue{atom, 0}, AtomLess);
  if (it != values_.end() && it->atom == atom) {
    it->value = value;
  } else {
    values_.insert(it, FunctionValue{atom, value});
    for (int i = 0; i < atom.arity; ++i) AddObject(atom.args[i]);
  }
}

void State::EraseValue(const GroundAtom& atom) {
  auto it = std::lower_bound(values_.begin(), values_.end(), FunctionValue{atom, 0}, AtomLess);
  if (it != values_.end() && it->atom == atom) values_.erase(it);
}

uint64_t State::Hash() const {
  uint64_t h = 0x5eed;
  for (ObjectId o : objects_) h = Mix(h, static_cast<uint32_t>(o));
  h = Mix(h, 0xa70a5);
  for (const auto& a : atoms_) h = HashAtom(h, a);
  h = Mix(h, 0xf00c);
  for (const auto& v : values_) {
    h = HashAtom(h, v.atom);
    uint64_t bits;
    static_assert(sizeof bits == sizeof v.value);
    const double value = v.value == 0 ? 0.0 : v.value;  // -0 and +0 are equal
    __builtin_memcpy(&bits, &value, sizeof bits);
    h = Mix(h, bits);
  }
  return h;
}

StateChange Difference(const State& before, const State& after) {
  StateChange c;
  std::set_difference(after.atoms().begin(), after.atoms().end(), before.atoms().begin(),
                      before.atoms().end(), std::back_inserter(c.added));
  std::set_difference(before.atoms().begin(), before.atoms().end(), after.atoms().begin(),
                      after.atoms().end(), std::back_inserter(c.deleted));
  // Merge the two sorted value lists.
  const auto& b = before.values();
  const auto& a = after.values();
  size_t i = 0, j = 0;
  while (i < b.size() || j < a.size()) {
    StateChange::ValueChange vc;
    if (j == a.size() || (i < b.size() && b[i].atom < a[j].atom)) {
      vc = {b[i].atom, true, b[i].value, false, 0};
      ++i;
    } else if (i == b.size() || a[j].atom < b[i].atom) {
      vc = {a[j].atom, false, 0, true, a[j].value};
      ++j;
    } else {
      if (b[i].value == a[j].value) {
        ++i, ++j;
        continue;
      }
      vc = {a[j].atom, true, b[i].value, true, a[j].value};
      ++i, ++j;
    }
    c.values.push_back(vc);
  }
  return c;
}

void Experience::UnifyObjects() {
  for (ObjectId o : pre.objects()) post.AddObject(o);
  for (ObjectId o : post.objects()) pre.AddObject(o);
  for (int i = 0; i < action.arity; ++i) {
    pre.AddObject(action.args[i]);
    post.AddObject(action.args[i]);
  }
}

std::string FormatNumber(double value) {
  if (std::isfinite(value) && value == std::floor(value) && std::fabs(value) < 1e15) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(value));
    return buf;
  }
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, res.ptr);
}

std::string ToString(const Vocabulary& v, const GroundAtom& atom) {
  std::string s = v.at(atom.symbol).name;
  s += '(';
  for (int i = 0; i < atom.arity; ++i) {
    if (i) s += ' ';
    s += std::to_string(atom.args[i]);
  }
  s += ')';
  return s;
}

std::string ToString(const Vocabulary& v, const FunctionValue& value) {
  return ToString(v, value.atom) + "=" + FormatNumber(value.value);
}

std::string ToString(const Vocabulary& v, const State& state) {
  // Merge atoms and values by symbol so each symbol's literals stand together.
  std::string s;
  size_t i = 0, j = 0;
  const auto& atoms = state.atoms();
  const auto& values = state.values();
  while (i < atoms.size() || j < values.size()) {
    if (j == values.size() || (i < atoms.size() && atoms[i].symbol <= values[j].atom.symbol)) {
      s += ToString(v, atoms[i++]);
    } else {
      s += ToString(v, values[j++]);
    }
    s += ' ';
  }
  return s;
}

}  // namespace rulelab
