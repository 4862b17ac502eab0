// Fuzzes the SASAS experience parser with the desktop vocabulary: any input either fails with
// an Error or gives experiences that check, prepare and score, and (when the text format can
// hold them) write and read back to themselves.
#include <cstddef>
#include <cstdint>
#include <set>
#include <string_view>

#include "engine/formats/prada_check.h"
#include "fuzz_common.h"

namespace rulelab::fuzz {
namespace {

// Whether WriteExperiences can represent `e` exactly: every object is mentioned by a
// primitive fact or the action (a state line lists facts, not objects), and neither state
// is empty (an empty line is skipped on reading).
bool Writable(const Experience& e) {
  if (e.pre.atoms().empty() && e.pre.values().empty()) return false;
  if (e.post.atoms().empty() && e.post.values().empty()) return false;
  std::set<ObjectId> mentioned;
  auto add = [&](const GroundAtom& a) { mentioned.insert(a.args.begin(), a.args.begin() + a.arity); };
  for (const State* s : {&e.pre, &e.post}) {
    for (const auto& a : s->atoms()) add(a);
    for (const auto& fv : s->values()) add(fv.atom);
  }
  add(e.action);
  return std::vector<ObjectId>(mentioned.begin(), mentioned.end()) == e.pre.objects();
}

}  // namespace
}  // namespace rulelab::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rulelab;
  const Vocabulary& v = fuzz::Desktop();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto parsed = prada::ParseExperiences(v, text, "fuzz.dat");
  if (!parsed.ok()) return 0;
  const prada::ExperienceFile& file = parsed.value();
  FUZZ_CHECK(file.experiences.size() == file.pre_state.size());
  FUZZ_CHECK(file.experiences.size() == file.action_line.size());
  for (const Experience& e : file.experiences) FUZZ_CHECK(e.pre.objects() == e.post.objects());
  (void)prada::Check(v, file);
  auto prepared = PrepareAll(v, file.experiences);
  if (prepared.ok()) (void)ScoreRuleSet(fuzz::DesktopRules(), prepared.value(), ScoreParameters{});

  bool writable = true;
  for (const Experience& e : file.experiences) writable = writable && fuzz::Writable(e);
  if (!writable) return 0;
  const std::string written = prada::WriteExperiences(v, file.experiences);
  auto again = prada::ParseExperiences(v, written, "written.dat");
  FUZZ_CHECK(again.ok());
  FUZZ_CHECK(again.value().experiences == file.experiences);
  FUZZ_CHECK(prada::WriteExperiences(v, again.value().experiences) == written);
  return 0;
}
