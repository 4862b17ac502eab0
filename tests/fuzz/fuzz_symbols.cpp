// Fuzzes the symbols-file parser: any input either fails with an Error or gives a vocabulary
// that writes and reads back to itself (as text and as JSON) and derives on a small state.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "api/json_mapping.h"
#include "engine/logic/facts.h"
#include "fuzz_common.h"

namespace rulelab::fuzz {
namespace {

// A state over three objects with some primitive facts of every primitive symbol.
State SmallState(const Vocabulary& v) {
  State s;
  for (ObjectId o : {10, 11, 12}) s.AddObject(o);
  for (SymbolId id = 0; id < v.size(); ++id) {
    const Symbol& sym = v.at(id);
    if (!sym.is_primitive()) continue;
    GroundAtom a;
    a.symbol = id;
    a.arity = static_cast<uint8_t>(sym.arity);
    for (int k = 0; k < 3; ++k) {  // three atoms per symbol, spread over the objects
      for (int i = 0; i < sym.arity; ++i) a.args[static_cast<size_t>(i)] = 10 + (id + k + i * k) % 3;
      if (sym.is_function()) {
        s.SetValue(a, sym.range_values.empty() ? k : sym.range_values[static_cast<size_t>(k) % sym.range_values.size()]);
      } else {
        s.SetAtom(a, true);
      }
    }
  }
  return s;
}

}  // namespace
}  // namespace rulelab::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rulelab;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto parsed = prada::ParseSymbols(text, "fuzz.dat");
  if (!parsed.ok()) return 0;
  const Vocabulary& v = parsed.value();
  const std::string written = prada::WriteSymbols(v);
  auto again = prada::ParseSymbols(written, "written.dat");
  FUZZ_CHECK(again.ok());
  FUZZ_CHECK(again.value() == v);
  FUZZ_CHECK(prada::WriteSymbols(again.value()) == written);
  auto from_json = api::VocabularyFromJson(api::ToJson(v));
  FUZZ_CHECK(from_json.ok());
  FUZZ_CHECK(from_json.value() == v);
  for (const Symbol& s : v.symbols()) {
    if (s.is_derived() && s.definition.num_vars > 8) return 0;  // 3^num_vars assignments
  }
  auto facts = Facts::Derive(v, fuzz::SmallState(v));
  FUZZ_CHECK(facts.ok());
  for (SymbolId id = 0; id < v.size(); ++id) {
    if (v.at(id).is_action()) continue;
    if (v.at(id).is_function()) {
      (void)facts.value().Values(id);
    } else {
      (void)facts.value().TrueAtoms(id);
    }
  }
  return 0;
}
