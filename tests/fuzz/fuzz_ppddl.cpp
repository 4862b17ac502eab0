// Fuzzes the PPDDL reader and what follows it: any input either fails with an Error or gives
// trees that write and read back to the same text; a domain with a problem for it imports
// (within small limits) to rules that validate, and the imported model exports to PPDDL that
// reads back and writes again the same.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "engine/formats/ppddl_check.h"
#include "engine/formats/ppddl_export.h"
#include "engine/formats/ppddl_model.h"
#include "engine/formats/ppddl_parser.h"
#include "engine/formats/ppddl_writer.h"
#include "fuzz_common.h"

namespace rulelab::fuzz {
namespace {

void CheckRoundTrip(const std::string& text, bool domain) {
  auto again = ppddl::ParseDocument(text, "written.pddl");
  FUZZ_CHECK(again.ok());
  if (domain) {
    FUZZ_CHECK(again.value().domains.size() == 1);
    FUZZ_CHECK(ppddl::WriteDomain(again.value().domains[0]) == text);
  } else {
    FUZZ_CHECK(again.value().problems.size() == 1);
    FUZZ_CHECK(ppddl::WriteProblem(again.value().problems[0]) == text);
  }
}

}  // namespace
}  // namespace rulelab::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rulelab;
  if (size > 16384) return 0;  // parsing is linear; the import below is not
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto doc = ppddl::ParseDocument(text, "fuzz.pddl");
  if (!doc.ok()) return 0;
  for (const ppddl::Domain& d : doc.value().domains) fuzz::CheckRoundTrip(ppddl::WriteDomain(d), true);
  for (const ppddl::Problem& p : doc.value().problems) fuzz::CheckRoundTrip(ppddl::WriteProblem(p), false);
  if (doc.value().domains.empty() || doc.value().problems.empty()) return 0;
  const ppddl::Domain& domain = doc.value().domains[0];
  const ppddl::Problem& problem = doc.value().problems[0];
  ppddl::ImportLimits limits;
  limits.max_combinations = 256;
  limits.max_outcomes = 256;
  limits.max_effect_size = 2048;
  if (problem.objects.size() > 12) return 0;
  auto model = ppddl::Import(domain, problem, limits);
  if (!model.ok()) return 0;
  const Vocabulary& v = *model.value().vocabulary;
  for (const Rule& r : model.value().rules.rules) FUZZ_CHECK(ValidateRule(v, r, 1e-6).ok());
  FUZZ_CHECK(model.value().initial.objects().size() == model.value().objects.size());
  if (model.value().rules.rules.size() > 16) return 0;  // the export's coverage formulas grow with rules²
  for (ppddl::NoiseMapping noise : {ppddl::NoiseMapping::kNoChange, ppddl::NoiseMapping::kDeadEnd}) {
    ppddl::ExportOptions options;
    options.noise = noise;
    auto exported = ppddl::ExportPpddl(v, model.value().rules, options, &model.value().initial, &model.value().goal);
    if (!exported.ok()) continue;
    fuzz::CheckRoundTrip(ppddl::WriteDomain(exported.value().domain), true);
    fuzz::CheckRoundTrip(ppddl::WriteProblem(*exported.value().problem), false);
  }
  return 0;
}
