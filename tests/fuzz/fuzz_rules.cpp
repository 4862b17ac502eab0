// Fuzzes the rules-file parser with the desktop vocabulary: any input either fails with an
// Error or gives a rule set that writes and reads back to itself (as text and as JSON) and
// scores on a few desktop experiences.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "api/json_mapping.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rulelab;
  const Vocabulary& v = fuzz::Desktop();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto parsed = prada::ParseRules(v, text, "fuzz.dat");
  if (!parsed.ok()) return 0;
  const RuleSet& rs = parsed.value();
  for (const Rule& r : rs.rules) FUZZ_CHECK(ValidateRule(v, r).ok());
  const std::string written = prada::WriteRules(v, rs);
  auto again = prada::ParseRules(v, written, "written.dat");
  FUZZ_CHECK(again.ok());
  FUZZ_CHECK(again.value() == rs);
  FUZZ_CHECK(prada::WriteRules(v, again.value()) == written);
  auto from_json = api::RuleSetFromJson(v, api::Json::parse(api::ToJson(v, rs).dump()));
  FUZZ_CHECK(from_json.ok());
  FUZZ_CHECK(from_json.value() == rs);
  if (fuzz::SmallRules(rs)) (void)ScoreRuleSet(rs, fuzz::DesktopExperiences(), ScoreParameters{});
  return 0;
}
