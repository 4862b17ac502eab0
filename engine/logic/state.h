// Ground atoms, states, actions and experiences: the value types that flow through rulelab.
//
// A State holds only primitive facts (closed world: an atom not listed is false; a function
// value not listed is undefined). Derived facts are never stored; Facts (facts.h) computes
// them on demand. Every container is kept in canonical order, so equal states compare and
// print equally and hash the same.
#pragma once

#include <array>
#include <compare>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/logic/vocabulary.h"

namespace rulelab {

// A symbol applied to objects: on(65 60), size(65), grab(65), inhandNil().
struct GroundAtom {
  SymbolId symbol = 0;
  uint8_t arity = 0;
  std::array<ObjectId, kMaxArity> args{};  // slots at and after `arity` are 0

  GroundAtom() = default;
  GroundAtom(SymbolId s, std::initializer_list<ObjectId> a);
  auto operator<=>(const GroundAtom&) const = default;
  bool operator==(const GroundAtom&) const = default;
};

// A function atom with its value: size(65)=3.
struct FunctionValue {
  GroundAtom atom;
  double value = 0;
  auto operator<=>(const FunctionValue&) const = default;
  bool operator==(const FunctionValue&) const = default;
};

class State {
 public:
  State() = default;
  // Builds a state from unordered parts; sorts and removes duplicates. Objects mentioned in
  // atoms or values are added to the object set. For a function atom listed twice the last
  // value wins.
  State(std::vector<ObjectId> objects, std::vector<GroundAtom> atoms,
        std::vector<FunctionValue> values);

  const std::vector<ObjectId>& objects() const { return objects_; }
  const std::vector<GroundAtom>& atoms() const { return atoms_; }
  const std::vector<FunctionValue>& values() const { return values_; }

  bool HasObject(ObjectId o) const;
  bool Holds(const GroundAtom& atom) const;
  // The value of a function atom, or nullptr when undefined.
  const double* Value(const GroundAtom& atom) const;

  void AddObject(ObjectId o);
  // Make `atom` true or false.
  void SetAtom(const GroundAtom& atom, bool value);
  void SetValue(const GroundAtom& atom, double value);
  void EraseValue(const GroundAtom& atom);

  bool operator==(const State&) const = default;
  // 64-bit hash of the canonical form; equal states hash equally.
  uint64_t Hash() const;

 private:
  void AddObjectsOf(const GroundAtom& atom);
  std::vector<ObjectId> objects_;      // sorted, unique
  std::vector<GroundAtom> atoms_;      // primitive predicate atoms that hold; sorted, unique
  std::vector<FunctionValue> values_;  // primitive function values; sorted by atom, unique atoms
};

// The primitive difference between two states: what an outcome must reproduce.
struct StateChange {
  std::vector<GroundAtom> added;    // true after, false before
  std::vector<GroundAtom> deleted;  // true before, false after
  struct ValueChange {
    GroundAtom atom;
    bool had_before = false;
    double before = 0;
    bool has_after = false;
    double after = 0;
    bool operator==(const ValueChange&) const = default;
  };
  std::vector<ValueChange> values;  // function atoms whose value (or definedness) changed
  bool empty() const { return added.empty() && deleted.empty() && values.empty(); }
  size_t size() const { return added.size() + deleted.size() + values.size(); }
  bool operator==(const StateChange&) const = default;
};
StateChange Difference(const State& before, const State& after);

// One transition: the agent took `action` in `pre` and observed `post`. `weight` counts how
// many identical (or, under abstract reduction, isomorphic) transitions it stands for.
struct Experience {
  State pre;
  GroundAtom action;
  State post;
  double weight = 1.0;

  // Makes the object sets of pre and post equal (their union plus the action's arguments):
  // derived symbols quantify over the objects, so both states must range over the same ones.
  void UnifyObjects();
  bool changed() const { return !(pre.atoms() == post.atoms() && pre.values() == post.values()); }
  bool operator==(const Experience&) const = default;
};

// Formatting in libPRADA's syntax: on(65 60), size(65)=3, inhandNil().
std::string ToString(const Vocabulary& v, const GroundAtom& atom);
std::string ToString(const Vocabulary& v, const FunctionValue& value);
// All atoms then all values, each followed by one space (libPRADA's state-line style).
std::string ToString(const Vocabulary& v, const State& state);
std::string FormatNumber(double value);  // integers without a decimal point; else shortest round-trip

}  // namespace rulelab
