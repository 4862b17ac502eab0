// Fuzzes the strict JSON rule-set reader (api/json_mapping.h) with the desktop vocabulary: any
// JSON either fails with an Error (which renders as a JSON error body) or gives a rule set that
// encodes and decodes back to itself and scores on a few desktop experiences.
#include <cstddef>
#include <cstdint>

#include "api/json_mapping.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rulelab;
  const Vocabulary& v = fuzz::Desktop();
  const api::Json j = api::Json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return 0;
  auto parsed = api::RuleSetFromJson(v, j);
  if (!parsed.ok()) {
    (void)api::ErrorJson(parsed.error()).dump();
    return 0;
  }
  const RuleSet& rs = parsed.value();
  for (const Rule& r : rs.rules) FUZZ_CHECK(ValidateRule(v, r).ok());
  const std::string encoded = api::ToJson(v, rs).dump();
  auto again = api::RuleSetFromJson(v, api::Json::parse(encoded));
  FUZZ_CHECK(again.ok());
  FUZZ_CHECK(again.value() == rs);
  FUZZ_CHECK(api::ToJson(v, again.value()).dump() == encoded);
  if (fuzz::SmallRules(rs)) (void)ScoreRuleSet(rs, fuzz::DesktopExperiences(), ScoreParameters{});
  return 0;
}
