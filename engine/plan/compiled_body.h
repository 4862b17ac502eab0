// A derived symbol's definition body compiled against a GroundModel's belief layout, for the
// hot loops of belief derivation (belief.cpp) and of the additive heuristic (heuristic.cpp):
// its literals grouped by the level of free variables at which they become decidable (as Facts
// evaluates them), each with the strides that turn variable values into its flat index.
#pragma once

#include <array>
#include <vector>

#include "engine/plan/grounding.h"

namespace rulelab::plan {

struct CompiledLiteral {
  uint32_t base = 0;
  uint8_t arity = 0;
  bool positive = true;
  std::array<int8_t, kMaxArity> var{};
  std::array<uint32_t, kMaxArity> stride{};
  uint32_t Index(const int* vars) const {
    uint32_t k = base;
    for (int i = 0; i < arity; ++i) k += static_cast<uint32_t>(vars[var[static_cast<size_t>(i)]]) * stride[static_cast<size_t>(i)];
    return k;
  }
};

struct CompiledBody {
  SymbolId symbol = 0;
  int arity = 0;
  int num_free = 0;
  std::vector<std::vector<CompiledLiteral>> at_level;  // size num_free + 1

  CompiledBody(const GroundModel& m, SymbolId s) : symbol(s) {
    const Symbol& sym = m.vocabulary().at(s);
    arity = sym.arity;
    num_free = sym.definition.num_vars - arity;
    at_level.resize(static_cast<size_t>(num_free) + 1);
    const uint32_t n = static_cast<uint32_t>(m.num_objects());
    for (const DefinitionLiteral& l : sym.definition.body) {
      CompiledLiteral c;
      c.base = m.table(l.symbol).base;
      c.arity = l.arity;
      c.positive = l.positive;
      int level = 0;
      uint32_t stride = 1;
      for (int i = l.arity; i-- > 0;) {
        c.var[static_cast<size_t>(i)] = l.vars[static_cast<size_t>(i)];
        c.stride[static_cast<size_t>(i)] = stride;
        stride *= n;
        level = std::max(level, l.vars[static_cast<size_t>(i)] - arity + 1);
      }
      at_level[static_cast<size_t>(level)].push_back(c);
    }
  }
};

}  // namespace rulelab::plan
