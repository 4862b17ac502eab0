#include "api/sweep_json.h"

#include <algorithm>

#include "api/json_check.h"
#include "api/world_spec.h"

namespace rulelab::api {

using namespace check;

namespace {

// The error with its member path `from` (and what lies under it) renamed `to`: "learner.alpha"
// from "learner.alpha" to "grid.learner.alpha[1]"; "learner.alfa" from "learner" to
// "grid.learner[0]" gives "grid.learner[0].alfa".
Error Renamed(const Error& e, const std::string& from, const std::string& to) {
  const std::string& f = e.field();
  if (f.compare(0, from.size(), from) != 0 || (f.size() > from.size() && f[from.size()] != '.' && f[from.size()] != '[')) {
    return e.WithContext(to);
  }
  const std::string field = to + f.substr(from.size());
  std::string message = e.message();
  if (message.compare(0, f.size() + 2, f + ": ") == 0) {
    message = field + message.substr(f.size());
  } else {
    message = field + ": " + message;
  }
  return Error(e.code(), message, field);
}

// One part of a cell (the base, an entry of "cells", a grid value; or, with whole limits, the
// cell itself): its world string, if any, and the rest read as an experiment request.
struct Part {
  std::optional<std::string> world;
  ExperimentRequest request;
};

Result<Part> PartFromJson(const Json& j, const std::string& path, const ExperimentLimits& limits) {
  if (!j.is_object()) return Bad(path, "expected an object (an experiment)", "spec");
  Part part;
  Json rest = j;
  if (j.contains("world")) {
    const std::string wp = Member(path, "world");
    if (!j["world"].is_string()) {
      return Bad(wp, "a world string (rules:<dir>, rules:<symbols>,<rules>,<state>, desk:<scenario>, ppddl:<domain>,<problem>)");
    }
    part.world = j["world"].get<std::string>();
    auto spec = ParseWorldSpec(*part.world);
    if (!spec.ok()) return Renamed(spec.error(), "world", wp);
    rest.erase("world");
  }
  RULELAB_ASSIGN_OR_RETURN(part.request, ExperimentRequestFromJson(rest, limits, path));
  return part;
}

// The member paths of the values `j` sets (objects descended, anything else a leaf).
void Leaves(const Json& j, const std::string& path, std::vector<std::string>& out) {
  if (j.is_object() && !j.empty()) {
    for (auto it = j.begin(); it != j.end(); ++it) Leaves(it.value(), Member(path, it.key()), out);
  } else if (!path.empty()) {
    out.push_back(path);
  }
}

// {"a": {"b": value}} for path "a.b".
Json AtPath(const std::string& path, const Json& value) {
  Json out = value;
  size_t end = path.size();
  while (true) {
    const size_t dot = path.rfind('.', end - 1);
    const std::string key = path.substr(dot == std::string::npos ? 0 : dot + 1, end - (dot == std::string::npos ? 0 : dot + 1));
    out = Json{{key, std::move(out)}};
    if (dot == std::string::npos) return out;
    end = dot;
  }
}

// The value at a member path, or null.
Json ValueAt(const Json& j, const std::string& path) {
  const Json* at = &j;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!at->is_object() || !at->contains(key)) return nullptr;
    at = &(*at)[key];
    if (dot == std::string::npos) return *at;
    start = dot + 1;
  }
}

std::string LabelText(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

// Names of [a-z_] joined by dots: "learner.alpha".
bool IsMemberPath(const std::string& p) {
  bool name = false;  // inside a name
  for (char c : p) {
    if (c == '.') {
      if (!name) return false;
      name = false;
    } else if ((c >= 'a' && c <= 'z') || c == '_') {
      name = true;
    } else {
      return false;
    }
  }
  return name;
}

bool Overlaps(const std::string& a, const std::string& b) {
  auto under = [](const std::string& x, const std::string& y) {  // x is y or lies under it
    return x.compare(0, y.size(), y) == 0 && (x.size() == y.size() || x[y.size()] == '.');
  };
  return under(a, b) || under(b, a);
}

// The cell's experiment, the world string included: what the manifest holds.
Json CellJson(const SweepCell& c) {
  Json j = ToJson(c.request);
  j["world"] = c.world;
  return j;
}

}  // namespace

long long SweepSpec::Pairs() const {
  long long n = 0;
  for (const SweepCell& c : cells) n += c.request.runs;
  return n;
}

Result<SweepSpec> SweepSpecFromJson(const Json& j) {
  if (!j.is_object()) return Error::InvalidArgument("spec: expected an object");
  RULELAB_RETURN_IF_ERROR(CheckObject(j, "", {"name", "description", "base", "cells", "grid"}, {}, "spec"));
  SweepSpec out;
  if (j.contains("name")) {
    RULELAB_ASSIGN_OR_RETURN(out.name, GetString(j["name"], "name"));
  }
  if (j.contains("description")) {
    if (auto d = GetString(j["description"], "description"); !d.ok()) return d.error();
  }
  ExperimentLimits part_limits = kSweepCellLimits;
  part_limits.whole = false;

  const Json base = j.contains("base") ? j["base"] : Json::object();
  if (auto part = PartFromJson(base, "base", part_limits); !part.ok()) return part.error();

  std::vector<Json> entries;
  std::vector<std::string> entry_leaves;
  if (j.contains("cells")) {
    RULELAB_ASSIGN_OR_RETURN(const Json* cells, GetArray(j["cells"], "cells"));
    if (cells->empty()) return Bad("cells", "expected at least one cell (or leave \"cells\" out)", "spec");
    for (size_t i = 0; i < cells->size(); ++i) {
      const std::string path = Index("cells", i);
      if (auto part = PartFromJson((*cells)[i], path, part_limits); !part.ok()) return part.error();
      entries.push_back((*cells)[i]);
      std::vector<std::string> leaves;
      Leaves((*cells)[i], "", leaves);
      for (const std::string& l : leaves) {
        if (std::find(entry_leaves.begin(), entry_leaves.end(), l) == entry_leaves.end()) entry_leaves.push_back(l);
      }
    }
  } else {
    entries.push_back(Json::object());
  }

  struct Axis {
    std::string path;
    std::vector<Json> values;
  };
  std::vector<Axis> axes;
  long long points = 1;
  if (j.contains("grid")) {
    const Json& grid = j["grid"];
    if (!grid.is_object() || grid.empty()) return Bad("grid", "expected an object of axes: {\"<member path>\": [values]}", "spec");
    for (auto it = grid.begin(); it != grid.end(); ++it) {
      const std::string axis_path = Member("grid", it.key());
      if (!IsMemberPath(it.key())) {
        return Bad(axis_path, "an axis is a member path such as \"learner.alpha\"", "spec");
      }
      if (!it.value().is_array() || it.value().empty() || it.value().size() > kMaxSweepAxisValues) {
        return Bad(axis_path, "expected a list of 1 to " + std::to_string(kMaxSweepAxisValues) + " values", "spec");
      }
      Axis axis{it.key(), {}};
      for (size_t v = 0; v < it.value().size(); ++v) {
        auto part = PartFromJson(AtPath(axis.path, it.value()[v]), "", part_limits);
        if (!part.ok()) return Renamed(part.error(), axis.path, Index(axis_path, v));
        axis.values.push_back(it.value()[v]);
      }
      for (size_t i = 0; i < entries.size(); ++i) {
        std::vector<std::string> leaves;
        Leaves(entries[i], "", leaves);
        for (const std::string& l : leaves) {
          if (Overlaps(l, axis.path)) {
            return Bad(Member(Index("cells", i), l), "also set by the grid's axis '" + axis.path + "'", "spec");
          }
        }
      }
      points *= static_cast<long long>(axis.values.size());
      if (points * static_cast<long long>(entries.size()) > kMaxSweepCells) {
        return Bad("grid", "more than " + std::to_string(kMaxSweepCells) + " cells (cells × the grid's points)", "spec");
      }
      axes.push_back(std::move(axis));
    }
  }
  for (const Axis& a : axes) out.columns.push_back(a.path);
  for (const std::string& l : entry_leaves) out.columns.push_back(l);

  for (size_t i = 0; i < entries.size(); ++i) {
    for (long long p = 0; p < points; ++p) {
      Json cell = base;
      cell.merge_patch(entries[i]);
      long long rest = p;
      std::vector<size_t> index(axes.size());
      for (size_t a = axes.size(); a-- > 0;) {
        index[a] = static_cast<size_t>(rest % static_cast<long long>(axes[a].values.size()));
        rest /= static_cast<long long>(axes[a].values.size());
      }
      for (size_t a = 0; a < axes.size(); ++a) cell.merge_patch(AtPath(axes[a].path, axes[a].values[index[a]]));
      SweepCell c;
      std::string origin = j.contains("cells") ? Index("cells", i) : std::string();
      if (!axes.empty()) origin += std::string(origin.empty() ? "" : ", ") + "grid point " + std::to_string(p);
      c.origin = origin.empty() ? "base" : origin;
      const std::string context = "cell " + std::to_string(out.cells.size()) + " (" + c.origin + ")";
      auto part = PartFromJson(cell, "", kSweepCellLimits);
      if (!part.ok()) return part.error().WithContext(context);
      if (!part->world) {
        return Error::InvalidArgument(context + ": world: required (a world string, e.g. \"rules:data/worlds/slippery\")",
                                      "world");
      }
      if (Status s = ValidateSpec(ToExperimentSpec(part->request)); !s.ok()) return s.error().WithContext(context);
      c.world = *part->world;
      c.request = std::move(part->request);
      for (const std::string& column : out.columns) c.label.push_back(LabelText(ValueAt(CellJson(c), column)));
      out.cells.push_back(std::move(c));
    }
  }
  if (out.Pairs() > kMaxSweepPairs) {
    return Error::InvalidArgument("spec: " + std::to_string(out.Pairs()) + " (cell, run) pairs; at most " +
                                  std::to_string(kMaxSweepPairs) + ": fewer cells or runs, or several sweeps");
  }
  return out;
}

Result<SweepSpec> SweepSpecFromText(std::string_view text) {
  RULELAB_ASSIGN_OR_RETURN(const Json j, ParseText(text, "spec"));
  return SweepSpecFromJson(j);
}

std::string SweepManifestText(const SweepSpec& s) {
  Json cells = Json::array();
  for (const SweepCell& c : s.cells) cells.push_back({{"origin", c.origin}, {"label", c.label}, {"experiment", CellJson(c)}});
  return Json({{"version", 1}, {"name", s.name}, {"columns", s.columns}, {"cells", std::move(cells)}}).dump(1) + "\n";
}

ExperimentSpec ToExperimentSpec(const SweepCell& cell) { return ToExperimentSpec(cell.request); }

}  // namespace rulelab::api
