// rulelab score, rulelab check: reading and judging data and rules without learning.
#include <cstdio>
#include <memory>
#include <set>

#include "api/json_mapping.h"
#include "cli/commands.h"
#include "cli/common.h"
#include "engine/formats/prada_check.h"
#include "engine/logic/score.h"

namespace rulelab::cli {

namespace {

void AddScoreOptions(CLI::App* cmd, ScoreParameters& p) {
  cmd->add_option("--alpha", p.alpha, "penalty per rule literal")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("--p-min", p.p_min, "noise likelihood of a rule")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--p-min-default", p.p_min_default, "noise likelihood of the default rule")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

}  // namespace

void AddScoreCommand(CLI::App& app) {
  struct Options {
    std::string symbols, data, rules;
    ScoreParameters params;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("score", "score a rule set on experiences (Pasula et al. 2007, §5.1)");
  cmd->add_option("--symbols", opt->symbols, "libPRADA symbols file")->required();
  cmd->add_option("--data", opt->data, "libPRADA experience file (SASAS)")->required();
  cmd->add_option("--rules", opt->rules, "libPRADA rules file")->required();
  AddScoreOptions(cmd, opt->params);
  cmd->add_flag("--json", opt->json, "print one JSON object");
  cmd->callback([opt]() {
    const Vocabulary v = LoadSymbols(opt->symbols);
    const prada::ExperienceFile data = LoadExperiences(v, opt->data);
    const RuleSet rules = LoadRules(v, opt->rules);
    const auto prepared = OrExit(PrepareAll(v, data.experiences));
    const RuleSetScore s = ScoreRuleSet(rules, prepared, opt->params);
    if (opt->json) {
      std::printf("%s\n", api::ToJson(s, prepared.size()).dump().c_str());
      return;
    }
    std::printf("score           %s\n", FormatNumber(s.score).c_str());
    std::printf("log-likelihood  %s\n", FormatNumber(s.log_likelihood).c_str());
    std::printf("penalty         %s  (alpha %s)\n", FormatNumber(s.penalty).c_str(), FormatNumber(opt->params.alpha).c_str());
    std::printf("experiences     %zu\n", prepared.size());
    std::printf("rules           %zu (default rule included)\n\n", rules.rules.size() + 1);
    std::printf("%-6s %9s  %s\n", "rule", "covers", "action and context");
    for (size_t r = 0; r < rules.rules.size(); ++r) {
      const Rule& rule = rules.rules[r];
      std::printf("%-6zu %9d  %s  %s\n", r + 1, s.covered_count[r], ToString(v, rule.action).c_str(),
                  rule.context.empty() ? "--" : ToString(v, rule.context).c_str());
    }
    std::printf("%-6s %9d  (noise %s)\n", "dflt", s.covered_count.back(),
                FormatNumber(s.default_noise_probability).c_str());
  });
}

void AddCheckCommand(CLI::App& app) {
  struct Options {
    std::string symbols, data;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("check", "summarise experiences and compare their listed derived literals");
  cmd->add_option("--symbols", opt->symbols, "libPRADA symbols file")->required();
  cmd->add_option("--data", opt->data, "libPRADA experience file (SASAS)")->required();
  cmd->add_flag("--json", opt->json, "print one JSON object");
  cmd->callback([opt]() {
    const Vocabulary v = LoadSymbols(opt->symbols);
    const prada::ExperienceFile data = LoadExperiences(v, opt->data);
    const prada::CheckReport r = OrExit(prada::Check(v, data));
    if (opt->json) {
      api::Json details = api::Json::array();
      for (const auto& m : r.mismatches) {
        details.push_back({{"line", m.line + 1}, {"literal", m.literal}, {"problem", m.problem}});
      }
      api::Json out = {{"objects", r.objects},
                       {"states", r.states},
                       {"transitions", r.transitions},
                       {"actions", r.actions},
                       {"action_symbols", r.action_symbols},
                       {"unchanged_transitions", r.unchanged},
                       {"checked_derived_symbols", r.checked_symbols},
                       {"derived_mismatches", r.mismatches.size()},
                       {"mismatches", details}};
      std::printf("%s\n", out.dump().c_str());
      return;
    }
    std::printf("objects              %zu\n", r.objects);
    std::printf("states               %zu\n", r.states);
    std::printf("transitions          %zu (%zu without any change)\n", r.transitions, r.unchanged);
    std::printf("actions              %zu distinct ground actions of %zu action symbols\n", r.actions, r.action_symbols);
    std::string checked;
    for (const auto& s : r.checked_symbols) checked += (checked.empty() ? "" : " ") + s;
    std::printf("derived symbols      %s\n", checked.empty() ? "(none listed in the file)" : checked.c_str());
    std::printf("derived mismatches   %zu\n", r.mismatches.size());
    for (const auto& m : r.mismatches) {
      std::printf("  %s:%zu: %s: %s\n", opt->data.c_str(), m.line + 1, m.literal.c_str(), m.problem.c_str());
    }
  });
}

}  // namespace rulelab::cli
