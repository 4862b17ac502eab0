// rulelab export: a rule set (and a state and goal) as PPDDL for planners elsewhere
// (engine/formats/ppddl_export.h; the mapping is in docs/ppddl.md).
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/commands.h"
#include "cli/common.h"
#include "engine/formats/ppddl_export.h"
#include "engine/formats/ppddl_writer.h"
#include "engine/formats/prada_text.h"

namespace rulelab::cli {

namespace {

// "on(11 12) -inhand(13) clear(12)": ground literals over objects.
std::vector<Literal> ParseGoal(const Vocabulary& v, const std::string& text) {
  const std::string where = "--goal";
  std::vector<Literal> goal;
  for (const prada::RawLiteral& raw : OrExit(prada::ParseLiterals(text, where))) {
    Literal l;
    l.symbol = OrExit(prada::ResolveSymbol(v, raw, where));
    if (!raw.op.empty()) {
      throw Exit{kExitBadInput, where + ":" + std::to_string(raw.column) + ": '" + raw.name +
                                    "' compares a value; a PPDDL goal is a conjunction of literals"};
    }
    l.arity = static_cast<uint8_t>(raw.args.size());
    for (size_t i = 0; i < raw.args.size(); ++i) {
      const auto id = prada::ParseObjectId(raw.args[i]);
      if (!id) {
        throw Exit{kExitBadInput, where + ":" + std::to_string(raw.column) + ": '" + raw.args[i] +
                                      "' is not an object id (a goal is ground)"};
      }
      l.args[i] = Term::Object(*id);
    }
    l.relation = raw.negated ? Relation::kFalse : Relation::kTrue;
    goal.push_back(l);
  }
  if (goal.empty()) throw Exit{kExitBadInput, "--goal: no literals"};
  return goal;
}

}  // namespace

void AddExportCommand(CLI::App& app) {
  struct Options {
    std::string format = "ppddl", symbols, rules, state, goal, noise = "nochange", out;
    std::string domain_name = "rulelab", problem_name = "rulelab-problem";
    double goal_reward = -1;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("export", "write a rule set (and a state and goal) for planners elsewhere");
  cmd->add_option("--format", opt->format, "output format")->capture_default_str()->check(CLI::IsMember({"ppddl"}));
  cmd->add_option("--symbols", opt->symbols, "libPRADA symbols file")->required();
  cmd->add_option("--rules", opt->rules, "libPRADA rules file")->required();
  cmd->add_option("--state", opt->state, "a file whose first state line is the problem's initial state");
  cmd->add_option("--goal", opt->goal, "the goal, ground literals such as \"on(11 12) -inhand(13)\" (needs --state)");
  cmd->add_option("--goal-reward", opt->goal_reward, "reward for reaching the goal (:goal-reward, maximise reward)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--noise-as", opt->noise,
                  "the noise outcome and the default rule: nochange (nothing happens) or deadend (the episode "
                  "ends without the goal); see docs/ppddl.md")
      ->capture_default_str()
      ->check(CLI::IsMember({"nochange", "deadend"}));
  cmd->add_option("--domain-name", opt->domain_name, "the PPDDL domain's name")->capture_default_str();
  cmd->add_option("--problem-name", opt->problem_name, "the PPDDL problem's name")->capture_default_str();
  cmd->add_option("--out", opt->out, "directory for domain.pddl (and problem.pddl)")->required();
  cmd->callback([opt]() {
    if (!opt->goal.empty() && opt->state.empty()) throw Exit{kExitBadInput, "--goal needs --state (the problem's objects)"};
    if (opt->goal_reward >= 0 && opt->goal.empty()) throw Exit{kExitBadInput, "--goal-reward needs --goal"};
    const Vocabulary v = LoadSymbols(opt->symbols);
    const RuleSet rules = LoadRules(v, opt->rules);
    std::optional<State> state;
    if (!opt->state.empty()) state = LoadState(v, opt->state);
    std::optional<std::vector<Literal>> goal;
    if (!opt->goal.empty()) goal = ParseGoal(v, opt->goal);
    ppddl::ExportOptions options;
    options.noise = *ppddl::ParseNoiseMapping(opt->noise);
    options.domain_name = opt->domain_name;
    options.problem_name = opt->problem_name;
    if (opt->goal_reward >= 0) options.goal_reward = opt->goal_reward;
    const ppddl::Exported e =
        OrExit(ppddl::ExportPpddl(v, rules, options, state ? &*state : nullptr, goal ? &*goal : nullptr));
    std::error_code ec;
    std::filesystem::create_directories(opt->out, ec);
    if (ec) throw Exit{kExitFailure, "cannot create '" + opt->out + "': " + ec.message()};
    WriteTextFile(opt->out + "/domain.pddl", ppddl::WriteDomain(e.domain));
    std::printf("wrote %s/domain.pddl: %zu action schemas for %zu rules, noise as %s\n", opt->out.c_str(),
                e.domain.actions.size(), rules.rules.size(), opt->noise.c_str());
    if (e.problem) {
      WriteTextFile(opt->out + "/problem.pddl", ppddl::WriteProblem(*e.problem));
      std::printf("wrote %s/problem.pddl: %zu objects, %zu initial atoms%s\n", opt->out.c_str(),
                  e.problem->objects.size() + e.domain.constants.size(), e.problem->init.size(),
                  e.problem->goal ? ", a goal" : "");
    }
  });
}

}  // namespace rulelab::cli
