// rulelab learn, rulelab evaluate: learning rules from experiences and judging them on new ones.
#include <cstdio>
#include <memory>

#include "api/json_mapping.h"
#include "cli/commands.h"
#include "cli/common.h"
#include "engine/learn/learner.h"
#include "engine/logic/prediction.h"

namespace rulelab::cli {

namespace {

api::Json StatisticsJson(const learn::LearnStatistics& s) {
  api::Json ops = api::Json::array();
  for (const auto& o : s.search.operators) {
    ops.push_back({{"name", o.name},
                   {"weight", o.weight},
                   {"applied", o.applied},
                   {"candidates", o.candidates},
                   {"accepted", o.accepted},
                   {"seconds", o.seconds}});
  }
  const auto& p = s.phases;
  return {{"steps", s.search.steps},
          {"accepted_steps", s.search.accepted},
          {"hit_step_cap", s.search.hit_step_cap},
          {"operators", ops},
          {"phases",
           {{"coverage_seconds", p.coverage_seconds},
            {"outcome_seconds", p.outcome_seconds},
            {"fitting_seconds", p.fitting_seconds},
            {"rules_evaluated", p.rules_evaluated},
            {"cache_hits", p.cache_hits},
            {"coverage_tests", p.coverage_tests}}}};
}

}  // namespace

void AddLearnCommand(CLI::App& app) {
  struct Options {
    std::string symbols, data, out, language = "extended";
    learn::LearnerParameters params;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("learn", "learn a rule set from experiences (Pasula et al. 2007)");
  cmd->add_option("--symbols", opt->symbols, "libPRADA symbols file")->required();
  cmd->add_option("--data", opt->data, "libPRADA experience file (SASAS)")->required();
  auto& p = opt->params;
  cmd->add_option("--alpha", p.score.alpha, "penalty per rule literal")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("--p-min", p.score.p_min, "noise likelihood of a rule")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--p-min-default", p.score.p_min_default, "noise likelihood of the default rule")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", p.seed, "seed of the search")->capture_default_str();
  cmd->add_option("--max-steps", p.search.max_steps, "cap on search steps")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--rule-language", opt->language,
                  "rules the search may propose: extended (rulelab's) or prada (exactly libPRADA's, which it reads)")
      ->capture_default_str()
      ->check(CLI::IsMember({"extended", "prada"}));
  cmd->add_option("--out", opt->out, "write the rules to this file (libPRADA format)");
  cmd->add_flag("--json", opt->json, "print one JSON object");
  cmd->callback([opt]() {
    const Vocabulary v = LoadSymbols(opt->symbols);
    const prada::ExperienceFile data = LoadExperiences(v, opt->data);
    opt->params.operators.language = *learn::ParseRuleLanguage(opt->language);
    learn::Learner learner(v, opt->params);
    const learn::LearnReport learned = OrExit(learner.Fit(data.experiences));
    const RuleSet& rules = learned.rules;
    if (!opt->out.empty()) {
      WriteTextFile(opt->out, prada::WriteRules(v, rules));
      // Rules of the extended language may be ones libPRADA cannot read: say which.
      for (const prada::PradaReaderProblem& p : prada::PradaReaderProblems(v, rules)) {
        std::fprintf(stderr, "warning: %s: libPRADA cannot read %s\n", opt->out.c_str(), p.message.c_str());
      }
    }
    const double seconds = learned.statistics.seconds;
    if (opt->json) {
      api::Json out = {{"score", api::Number(learned.score)},
                       {"rule_language", opt->language},
                       {"seconds", seconds},
                       {"experiences", data.experiences.size()},
                       {"rules", api::ToJson(v, rules)},
                       {"statistics", StatisticsJson(learned.statistics)}};
      std::printf("%s\n", out.dump().c_str());
      return;
    }
    std::printf("%s\n", FormatRuleSet(v, rules).c_str());
    std::printf("score %s  (%zu rules + default, %zu experiences, %.3f ms, %d search steps)\n",
                FormatNumber(learned.score).c_str(), rules.rules.size(), data.experiences.size(), seconds * 1e3,
                learned.statistics.search.steps);
  });
}

void AddEvaluateCommand(CLI::App& app) {
  struct Options {
    std::string symbols, rules, data, truth;
    ScoreParameters params;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("evaluate", "judge a rule set on held-out experiences");
  cmd->add_option("--true-rules", opt->truth, "also report the mean variational distance to these true rules");
  cmd->add_option("--symbols", opt->symbols, "libPRADA symbols file")->required();
  cmd->add_option("--rules", opt->rules, "the rules to judge (libPRADA rules file)")->required();
  cmd->add_option("--data", opt->data, "held-out experiences (SASAS)")->required();
  cmd->add_option("--p-min", opt->params.p_min, "noise likelihood of a rule")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--p-min-default", opt->params.p_min_default, "noise likelihood of the default rule")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", opt->json, "print one JSON object");
  cmd->callback([opt]() {
    const Vocabulary v = LoadSymbols(opt->symbols);
    const RuleSet rules = LoadRules(v, opt->rules);
    const prada::ExperienceFile data = LoadExperiences(v, opt->data);
    const HeldOutEvaluation ev = OrExit(EvaluateHeldOut(v, rules, data.experiences, opt->params));
    double vd = -1;
    if (!opt->truth.empty()) {
      const RuleSet truth = LoadRules(v, opt->truth);
      vd = OrExit(MeanVariationalDistance(v, truth, rules, data.experiences));
    }
    if (opt->json) {
      api::Json out = {{"experiences", ev.experiences},
                       {"mean_log_likelihood", api::Number(ev.mean_log_likelihood)},
                       {"accuracy", ev.accuracy},
                       {"covered_by_rules", ev.covered_by_rules}};
      if (vd >= 0) out["variational_distance"] = vd;
      std::printf("%s\n", out.dump().c_str());
      return;
    }
    std::printf("experiences                 %zu\n", ev.experiences);
    std::printf("mean log-likelihood         %s\n", FormatNumber(ev.mean_log_likelihood).c_str());
    std::printf("most likely next state      %.4f right\n", ev.accuracy);
    std::printf("covered by a unique rule    %zu\n", ev.covered_by_rules);
    if (vd >= 0) std::printf("variational distance        %.4f (mean over the experiences' state-action pairs)\n", vd);
  });
}

}  // namespace rulelab::cli
