#include "api/world_spec.h"

#include "api/scenario_json.h"
#include "engine/formats/prada_experiences.h"
#include "engine/formats/prada_symbols.h"
#include "engine/formats/prada_text.h"
#include "engine/world/desk/builtins.h"

namespace rulelab::api {

namespace {

std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t comma = s.find(',', start);
    parts.push_back(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return parts;
    start = comma + 1;
  }
}

Result<WorldSpec> DataFromRequest(const WorldRequest& w) {
  auto v = prada::ParseSymbols(w.symbols, "world.symbols");
  if (!v.ok()) return Error::InvalidArgument(v.error().message(), "world.symbols");
  DataSpec data;
  data.vocabulary = std::make_shared<const Vocabulary>(std::move(v).value());
  if (w.experiences_json.is_array()) {
    RULELAB_ASSIGN_OR_RETURN(data.experiences,
                             ExperiencesFromJson(*data.vocabulary, w.experiences_json, "world.experiences"));
  } else {
    auto f = prada::ParseExperiences(*data.vocabulary, w.experiences_text, "world.experiences");
    if (!f.ok()) return Error::InvalidArgument(f.error().message(), "world.experiences");
    data.experiences = std::move(f).value().experiences;
  }
  if (data.experiences.empty()) return Error::InvalidArgument("world.experiences: no experiences", "world.experiences");
  return WorldSpec(std::move(data));
}

// A built-in rules world's files, read into texts: its directory's path must not show in
// errors, so anything that cannot be read is an unknown world.
Result<WorldSpec> BuiltinRulesWorld(const std::string& name, const std::string& data_dir) {
  const std::string dir = data_dir + "/worlds/" + name + "/";
  RulesWorldSpec r;
  r.source = RulesWorldSpec::Source::kTexts;
  for (auto [file, text] : {std::pair{"symbols.dat", &r.symbols}, {"rules.dat", &r.rules}, {"state.dat", &r.state}}) {
    auto read = prada::ReadFile(dir + file);
    if (!read.ok()) return Error::Semantic("unknown world '" + name + "'", "world.name");
    *text = std::move(read).value();
  }
  return WorldSpec(std::move(r));
}

// A PPDDL world: a built-in one's files read into texts (as for rules worlds, its directory's
// path must not show in errors), or the uploaded texts.
Result<WorldSpec> PpddlFromRequest(const WorldRequest& w, const std::string& data_dir) {
  PpddlWorldSpec p;
  p.source = PpddlWorldSpec::Source::kTexts;
  if (w.name.empty()) {
    p.domain = w.domain;
    p.problem = w.problem;
    return WorldSpec(std::move(p));
  }
  const std::string dir = data_dir + "/worlds/" + w.name + "/";
  auto domain = prada::ReadFile(dir + "domain.pddl");
  if (!domain.ok()) return Error::Semantic("unknown PPDDL world '" + w.name + "'", "world.name");
  auto problem = prada::ReadFile(dir + w.problem + ".pddl");
  if (!problem.ok()) {
    return Error::Semantic("PPDDL world '" + w.name + "' has no problem '" + w.problem + "'", "world.problem");
  }
  p.domain = std::move(domain).value();
  p.problem = std::move(problem).value();
  return WorldSpec(std::move(p));
}

}  // namespace

Result<WorldSpec> ParseWorldSpec(const std::string& spec) {
  const size_t colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if (kind == "rules") {
    std::vector<std::string> files = SplitCommas(rest);
    if (files.size() == 1 && !files[0].empty()) {
      const std::string dir = files[0];
      files = {dir + "/symbols.dat", dir + "/rules.dat", dir + "/state.dat"};
    }
    if (files.size() != 3) {
      return Error::InvalidArgument("world 'rules:' takes <symbols>,<rules>,<state> or a directory", "world");
    }
    RulesWorldSpec r;
    r.symbols = files[0];
    r.rules = files[1];
    r.state = files[2];
    return WorldSpec(std::move(r));
  }
  if (kind == "desk") {
    if (rest.empty()) return Error::InvalidArgument("world 'desk:' takes a scenario name or a .json file", "world");
    auto scenario = LoadScenario(rest);
    if (!scenario.ok()) return Error(scenario.error().code(), scenario.error().message(), "world");
    return WorldSpec(DeskWorldSpec{std::move(scenario).value()});
  }
  if (kind == "ppddl") {
    const std::vector<std::string> files = SplitCommas(rest);
    if (files.empty() || files.size() > 2 || files[0].empty()) {
      return Error::InvalidArgument("world 'ppddl:' takes <domain.pddl>,<problem.pddl> or one file with both", "world");
    }
    PpddlWorldSpec p;
    p.domain = files[0];
    p.problem = files.size() == 2 ? files[1] : "";
    return WorldSpec(std::move(p));
  }
  return Error::InvalidArgument("unknown world kind '" + kind + "' (rules:..., desk:..., ppddl:...)", "world");
}

Result<WorldSpec> WorldSpecFromRequest(const WorldRequest& w, const std::string& data_dir) {
  if (w.kind == WorldKind::kDesk) {
    auto scenario = desk::FindBuiltinScenario(w.scenario);
    if (!scenario) return Error::Semantic("unknown scenario '" + w.scenario + "'", "world.scenario");
    return WorldSpec(DeskWorldSpec{*std::move(scenario)});
  }
  if (w.kind == WorldKind::kRules && !w.name.empty()) {
    // A built-in world keeps the flip noise whatever "noise" says. So it has always been, and
    // sessions stored with "noise":"none" must replay as they ran: making "noise" apply here
    // needs a new version of the stored request.
    return BuiltinRulesWorld(w.name, data_dir);
  }
  if (w.kind == WorldKind::kPpddl) return PpddlFromRequest(w, data_dir);
  if (w.kind == WorldKind::kRules) {
    RulesWorldSpec r;
    r.source = RulesWorldSpec::Source::kTexts;
    r.symbols = w.symbols;
    r.rules = w.rules;
    r.state = w.state;
    r.noise = w.noise;
    return WorldSpec(std::move(r));
  }
  return DataFromRequest(w);
}

}  // namespace rulelab::api
