#include "api/scenario_json.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "api/json_check.h"
#include "engine/world/desk/builtins.h"

namespace rulelab::api {

namespace {

using desk::DeskObject;
using desk::ObjectKind;
using desk::Placement;
using desk::ScenarioDescription;

using namespace check;

Result<std::array<double, 2>> GetPoint(const Json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 2) return Bad(path, "expected [x, y] in metres");
  std::array<double, 2> p{};
  for (size_t k = 0; k < 2; ++k) {
    RULELAB_ASSIGN_OR_RETURN(p[k], GetNumber(j[k], Index(path, k)));
  }
  return p;
}

Result<DeskObject> ObjectFromJson(const Json& j, const std::string& path) {
  RULELAB_RETURN_IF_ERROR(CheckObject(j, path, {"id", "kind", "size", "at", "on", "in", "floor", "held", "closed"},
                                      {"id", "kind", "size"}));
  DeskObject o;
  RULELAB_ASSIGN_OR_RETURN(o.id, GetInteger(j["id"], Member(path, "id"), 10, 2147483647));
  RULELAB_ASSIGN_OR_RETURN(std::string kind, GetString(j["kind"], Member(path, "kind")));
  const auto k = desk::ParseObjectKind(kind);
  if (!k) return Bad(Member(path, "kind"), "unknown kind '" + kind + "' (block, ball, box)");
  o.kind = *k;
  RULELAB_ASSIGN_OR_RETURN(o.size, GetInteger(j["size"], Member(path, "size"), 1, 1000));
  int placements = 0;
  for (Placement::Kind pk : {Placement::Kind::kTable, Placement::Kind::kOn, Placement::Kind::kIn,
                             Placement::Kind::kFloor, Placement::Kind::kHand}) {
    const char* key = desk::PlacementKindName(pk);
    if (!j.contains(key)) continue;
    if (++placements > 1) return Bad(Member(path, key), "an object has one placement (at, on, in, floor or held)");
    o.placement.kind = pk;
    if (pk == Placement::Kind::kOn || pk == Placement::Kind::kIn) {
      RULELAB_ASSIGN_OR_RETURN(o.placement.support, GetInteger(j[key], Member(path, key), 10, 2147483647));
    } else {
      RULELAB_ASSIGN_OR_RETURN(auto p, GetPoint(j[key], Member(path, key)));
      o.placement.x = p[0];
      o.placement.y = p[1];
    }
  }
  if (placements == 0) return Bad(path, "missing a placement (at, on, in, floor or held)");
  if (j.contains("closed")) {
    if (o.kind != ObjectKind::kBox) return Bad(Member(path, "closed"), "only boxes have a lid");
    RULELAB_ASSIGN_OR_RETURN(o.closed, GetBool(j["closed"], Member(path, "closed")));
  }
  return o;
}

}  // namespace

Json ScenarioToJson(const ScenarioDescription& d) {
  Json objects = Json::array();
  for (const DeskObject& o : d.objects) {
    Json j = {{"id", o.id}, {"kind", desk::ObjectKindName(o.kind)}, {"size", o.size}};
    const char* key = desk::PlacementKindName(o.placement.kind);
    if (o.placement.kind == Placement::Kind::kOn || o.placement.kind == Placement::Kind::kIn) {
      j[key] = o.placement.support;
    } else {
      j[key] = {o.placement.x, o.placement.y};
    }
    if (o.kind == ObjectKind::kBox) j["closed"] = o.closed;
    objects.push_back(std::move(j));
  }
  Json j = {{"name", d.name},
            {"table", {{"id", d.table.id}, {"size", d.table.size}, {"width", d.table.width}, {"depth", d.table.depth}}},
            {"objects", objects},
            {"noise", {{"release_sd", d.noise.release_sd}, {"grasp_sd", d.noise.grasp_sd}}},
            {"settle_limit", d.settle_limit}};
  if (!d.notes.empty()) j["notes"] = d.notes;
  return j;
}

Result<ScenarioDescription> ScenarioFromJson(const Json& j, const std::string& path) {
  RULELAB_RETURN_IF_ERROR(CheckObject(j, path, {"name", "notes", "table", "objects", "noise", "settle_limit"},
                                      {"table", "objects"}, "scenario"));
  ScenarioDescription d;
  if (j.contains("name")) {
    RULELAB_ASSIGN_OR_RETURN(d.name, GetString(j["name"], Member(path, "name")));
  }
  if (j.contains("notes")) {
    RULELAB_ASSIGN_OR_RETURN(d.notes, GetString(j["notes"], Member(path, "notes")));
  }
  const std::string tp = Member(path, "table");
  const Json& t = j["table"];
  RULELAB_RETURN_IF_ERROR(CheckObject(t, tp, {"id", "size", "width", "depth"}, {"id"}));
  RULELAB_ASSIGN_OR_RETURN(d.table.id, GetInteger(t["id"], Member(tp, "id"), 10, 2147483647));
  if (t.contains("size")) {
    RULELAB_ASSIGN_OR_RETURN(d.table.size, GetInteger(t["size"], Member(tp, "size"), 0, 1000));
  }
  if (t.contains("width")) {
    RULELAB_ASSIGN_OR_RETURN(d.table.width, GetNumber(t["width"], Member(tp, "width")));
  }
  if (t.contains("depth")) {
    RULELAB_ASSIGN_OR_RETURN(d.table.depth, GetNumber(t["depth"], Member(tp, "depth")));
  }
  const std::string op = Member(path, "objects");
  if (!j["objects"].is_array()) return Bad(op, "expected an array of objects");
  for (size_t i = 0; i < j["objects"].size(); ++i) {
    RULELAB_ASSIGN_OR_RETURN(DeskObject o, ObjectFromJson(j["objects"][i], Index(op, i)));
    d.objects.push_back(o);
  }
  if (j.contains("noise")) {
    const std::string np = Member(path, "noise");
    const Json& n = j["noise"];
    RULELAB_RETURN_IF_ERROR(CheckObject(n, np, {"release_sd", "grasp_sd"}, {}));
    if (n.contains("release_sd")) {
      RULELAB_ASSIGN_OR_RETURN(d.noise.release_sd, GetNumber(n["release_sd"], Member(np, "release_sd")));
    }
    if (n.contains("grasp_sd")) {
      RULELAB_ASSIGN_OR_RETURN(d.noise.grasp_sd, GetNumber(n["grasp_sd"], Member(np, "grasp_sd")));
    }
  }
  if (j.contains("settle_limit")) {
    RULELAB_ASSIGN_OR_RETURN(d.settle_limit, GetNumber(j["settle_limit"], Member(path, "settle_limit")));
  }
  // The engine's checks name their fields relative to the scenario; prefix them with `path`.
  const Status valid = desk::ValidateScenario(d);
  if (!valid.ok()) {
    const Error& e = valid.error();
    const std::string field = Member(path, e.field());
    return Error(e.code(), path.empty() ? e.message() : path + "." + e.message(), field);
  }
  return d;
}

Result<ScenarioDescription> ParseScenario(std::string_view text, const std::string& source) {
  Json j = check::ParseStored(text);
  if (j.is_discarded()) return Error::Parse(source + ": not valid JSON");
  auto d = ScenarioFromJson(j);
  if (!d.ok()) return d.error().WithContext(source);
  return d;
}

Result<ScenarioDescription> LoadScenario(const std::string& name_or_path) {
  const bool file = name_or_path.find('/') != std::string::npos ||
                    (name_or_path.size() >= 5 && name_or_path.compare(name_or_path.size() - 5, 5, ".json") == 0);
  if (!file) {
    if (auto builtin = desk::FindBuiltinScenario(name_or_path)) return *std::move(builtin);
    std::string names;
    for (const std::string& n : desk::BuiltinScenarioNames()) names += (names.empty() ? "" : ", ") + n;
    return Error::NotFound("no built-in scenario '" + name_or_path + "' (" + names + "; or a path to a .json file)");
  }
  std::ifstream in(name_or_path, std::ios::binary);
  if (!in) return Error::Io("cannot open '" + name_or_path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return ParseScenario(text.str(), name_or_path);
}

}  // namespace rulelab::api
