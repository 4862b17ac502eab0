#include "api/session_json.h"

#include <cctype>

#include "api/learner_json.h"

namespace rulelab::api {

namespace {

Error Bad(const std::string& path, const std::string& what) { return Error::InvalidArgument(path + ": " + what, path); }

Result<std::string> Text(const Json& j, const std::string& path) {
  if (!j.is_string()) return Bad(path, "expected a string");
  return j.get<std::string>();
}

// Built-in names are single path components of letters, digits, '-' and '_'.
bool SafeName(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') return false;
  }
  return true;
}

Result<WorldRequest> WorldFromJson(const Json& j) {
  WorldRequest w;
  if (!j.is_object()) return Bad("world", "expected an object");
  if (j.contains("kind")) {
    RULELAB_ASSIGN_OR_RETURN(w.kind, Text(j["kind"], "world.kind"));
  }
  auto allow = [&](std::initializer_list<const char*> keys) -> Status {
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool ok = it.key() == "kind";
      for (const char* k : keys) ok = ok || it.key() == k;
      if (!ok) return Bad("world." + it.key(), "unknown member for a " + w.kind + " world");
    }
    return Status::Ok();
  };
  if (w.kind == "desk") {
    RULELAB_RETURN_IF_ERROR(allow({"scenario"}));
    if (j.contains("scenario")) {
      RULELAB_ASSIGN_OR_RETURN(w.scenario, Text(j["scenario"], "world.scenario"));
    }
    if (!SafeName(w.scenario)) return Bad("world.scenario", "not a scenario name");
  } else if (w.kind == "rules") {
    RULELAB_RETURN_IF_ERROR(allow({"name", "symbols", "rules", "state", "noise"}));
    w.scenario.clear();
    if (j.contains("name")) {
      RULELAB_ASSIGN_OR_RETURN(w.name, Text(j["name"], "world.name"));
      if (!SafeName(w.name)) return Bad("world.name", "not a world name");
      for (const char* k : {"symbols", "rules", "state"}) {
        if (j.contains(k)) return Bad(std::string("world.") + k, "give either a name or the three files");
      }
    } else {
      for (const char* k : {"symbols", "rules", "state"}) {
        if (!j.contains(k)) return Bad(std::string("world.") + k, "missing (or give a built-in world's name)");
      }
      RULELAB_ASSIGN_OR_RETURN(w.symbols, Text(j["symbols"], "world.symbols"));
      RULELAB_ASSIGN_OR_RETURN(w.rules, Text(j["rules"], "world.rules"));
      RULELAB_ASSIGN_OR_RETURN(w.state, Text(j["state"], "world.state"));
    }
    if (j.contains("noise")) {
      RULELAB_ASSIGN_OR_RETURN(w.noise, Text(j["noise"], "world.noise"));
      if (w.noise != "flip" && w.noise != "none") return Bad("world.noise", "must be \"flip\" or \"none\"");
    }
  } else if (w.kind == "data") {
    RULELAB_RETURN_IF_ERROR(allow({"symbols", "experiences"}));
    w.scenario.clear();
    w.noise.clear();
    if (!j.contains("symbols")) return Bad("world.symbols", "missing");
    if (!j.contains("experiences")) return Bad("world.experiences", "missing");
    RULELAB_ASSIGN_OR_RETURN(w.symbols, Text(j["symbols"], "world.symbols"));
    const Json& e = j["experiences"];
    if (e.is_string()) {
      w.experiences_text = e.get<std::string>();
    } else if (e.is_array()) {
      w.experiences_json = e;
    } else {
      return Bad("world.experiences", "expected SASAS text or an array of experiences");
    }
  } else {
    return Bad("world.kind", "unknown world kind '" + w.kind + "' (desk, rules or data)");
  }
  return w;
}

}  // namespace

learn::LearnerParameters DefaultSessionLearner() {
  learn::LearnerParameters p;
  p.mode = learn::LearningMode::kIncremental;
  p.reduction = learn::Reduction::kExact;
  return p;
}

Result<SessionRequest> SessionRequestFromJson(const Json& j) {
  if (!j.is_object()) return Error::InvalidArgument("body: expected a JSON object", "");
  SessionRequest r;
  r.learner = DefaultSessionLearner();
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k == "world") {
      RULELAB_ASSIGN_OR_RETURN(r.world, WorldFromJson(it.value()));
    } else if (k == "learner") {
      if (it.value().is_object() && it.value().contains("seed")) {
        return Bad("learner.seed", "the session's \"seed\" seeds its learner; give it at the top level");
      }
      RULELAB_ASSIGN_OR_RETURN(r.learner, LearnerParametersFromJson(it.value(), "learner", r.learner));
    } else if (k == "seed") {
      if (!it.value().is_number_unsigned() && !(it.value().is_number_integer() && it.value().get<long long>() >= 0)) {
        return Bad("seed", "expected a non-negative integer");
      }
      r.seed = it.value().get<uint64_t>();
    } else if (k == "name") {
      RULELAB_ASSIGN_OR_RETURN(r.name, Text(it.value(), "name"));
      if (r.name.size() > 200) return Bad("name", "at most 200 characters");
    } else {
      return Bad(k, "unknown member '" + k + "'");
    }
  }
  // The learner's seed follows the session's.
  r.learner.seed = r.seed;
  return r;
}

Json ToJson(const WorldRequest& w) {
  Json world = {{"kind", w.kind}};
  if (w.kind == "desk") {
    world["scenario"] = w.scenario;
  } else if (w.kind == "rules") {
    if (!w.name.empty()) {
      world["name"] = w.name;
    } else {
      world["symbols"] = w.symbols;
      world["rules"] = w.rules;
      world["state"] = w.state;
    }
    world["noise"] = w.noise;
  } else {
    world["symbols"] = w.symbols;
    world["experiences"] = w.experiences_json.is_array() ? w.experiences_json : Json(w.experiences_text);
  }
  return world;
}

Json ToJson(const SessionRequest& r) {
  Json learner = ToJson(r.learner);
  learner.erase("seed");
  Json out = {{"world", ToJson(r.world)}, {"learner", learner}, {"seed", r.seed}};
  if (!r.name.empty()) out["name"] = r.name;
  return out;
}

}  // namespace rulelab::api
