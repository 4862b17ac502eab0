// rulelab simulate: sampling experiences from a world.
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/common.h"
#include "engine/world/rules_world.h"

namespace rulelab::cli {

void AddSimulateCommand(CLI::App& app) {
  struct Options {
    std::string symbols, rules, state, out, noise;
    int steps = 100;
    int episode = 0;
    uint64_t seed = 1;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("simulate", "sample experiences (SASAS) from the rules world of a true rule set");
  cmd->add_option("--symbols", opt->symbols, "libPRADA symbols file")->required();
  cmd->add_option("--rules", opt->rules, "the true rules (libPRADA rules file)")->required();
  cmd->add_option("--state", opt->state, "the initial state (a file with one state line)")->required();
  cmd->add_option("--steps", opt->steps, "number of random actions")->capture_default_str()->check(CLI::Range(0, 10000000));
  cmd->add_option("--seed", opt->seed, "seed of the actions and outcomes")->capture_default_str();
  cmd->add_option("--episode-length", opt->episode, "reset to the initial state every this many steps (0: never)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--noise", opt->noise,
                  "what a noise outcome does: world (as the world's noise.dat declares; the default when it has one), "
                  "flip (one literal over the action's objects; the default otherwise) or none")
      ->check(CLI::IsMember({"world", "flip", "none"}));
  cmd->add_option("--out", opt->out, "write the experiences here (SASAS)")->required();
  cmd->callback([opt]() {
    RulesWorldDescription d = OrExit(LoadRulesWorld(opt->symbols, opt->rules, opt->state));
    if (!opt->noise.empty()) d.noise = *ParseNoiseModel(opt->noise);
    if (d.noise == NoiseModel::kDeclared && d.noise_rules.rules.empty()) {
      throw Exit{kExitBadInput, "--noise world: " + NoiseRulesPath(opt->rules) + " declares no noise rules"};
    }
    RulesWorld world(std::move(d));
    Rng rng(opt->seed);
    std::vector<Experience> experiences;
    experiences.reserve(static_cast<size_t>(opt->steps));
    for (int t = 0; t < opt->steps; ++t) {
      if (opt->episode > 0 && t > 0 && t % opt->episode == 0) world.Reset();
      experiences.push_back(OrExit(world.Step(world.RandomAction(rng), rng), kExitFailure));
    }
    WriteTextFile(opt->out, prada::WriteExperiences(world.vocabulary(), experiences));
    std::printf("wrote %d experiences to %s\n", opt->steps, opt->out.c_str());
  });
}

}  // namespace rulelab::cli
