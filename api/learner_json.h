// JSON of learner parameters and of a learner's whole state (save / restore).
//
//   parameters  {"mode":"incremental","reduction":"exact","weighted":true,"alpha":0.5,
//                "p_min":1e-10,"p_min_default":1e-11,"max_steps":10000,"rule_language":"extended",
//                "seed":1}
//               rule_language: "extended" (rulelab's) or "prada" (libPRADA's; engine/learn/rule_language.h);
//               absent in what older versions stored, read as "extended"
//   saved learner {"format":"rulelab-learner","version":1,"symbols":[...],"parameters":{...},
//                "experiences":[experience...],"experiences_seen":N,"updates":N,"searches":N,
//                "last_restart_size":N,"rules":[rule...],"rng":[w0,w1,w2,w3]}
// Numbers are written with enough digits to read back bit for bit; the generator's words
// are unsigned 64-bit integers.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "api/json_mapping.h"
#include "engine/learn/learner.h"

namespace rulelab::api {

inline constexpr int kLearnerFormatVersion = 1;

Json ToJson(const learn::LearnerParameters& p);
// Members not given keep `defaults`' values. Unknown members and bad values are errors.
Result<learn::LearnerParameters> LearnerParametersFromJson(const Json& j, const std::string& path,
                                                           const learn::LearnerParameters& defaults = {});

Json SaveLearner(const Vocabulary& v, const learn::LearnerState& state);

struct SavedLearner {
  std::unique_ptr<Vocabulary> vocabulary;
  learn::LearnerState state;
};
Result<SavedLearner> LoadSavedLearner(const Json& j);

// The same as JSON text (a session's stored snapshots, server/store.h).
std::string SavedLearnerText(const Vocabulary& v, const learn::LearnerState& state);
Result<SavedLearner> LoadSavedLearnerText(std::string_view text);

}  // namespace rulelab::api
