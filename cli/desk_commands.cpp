// rulelab world: random actions in the Bullet desk world, written as experiences.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

#include "api/scenario_json.h"
#include "cli/commands.h"
#include "cli/common.h"
#include "engine/world/desk/builtins.h"
#include "engine/world/desk/desk_world.h"

namespace rulelab::cli {

namespace {

struct RunSummary {
  int steps = 0;
  int performed = 0;
  int unsettled = 0;
  double simulated_seconds = 0;
  std::array<int, desk::kNumSurprises> surprises{};
  std::vector<double> wall_ms;                           // per action
  std::vector<double> performed_wall_ms;                 // per action that was simulated
  std::map<std::string, std::pair<int, int>> by_action;  // action symbol: taken, performed
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

void PrintSurprises(const RunSummary& s) {
  std::printf("\n%-14s %8s %10s\n", "action", "taken", "performed");
  for (const auto& [name, counts] : s.by_action) {
    std::printf("%-14s %8d %10d\n", name.c_str(), counts.first, counts.second);
  }
  std::printf("\n%-14s %8s %12s %16s\n", "surprise", "actions", "of actions", "of performed");
  for (int k = 0; k < desk::kNumSurprises; ++k) {
    const int n = s.surprises[static_cast<size_t>(k)];
    std::printf("%-14s %8d %11.1f%% %15.1f%%\n", desk::SurpriseName(static_cast<desk::Surprise>(k)), n,
                100.0 * n / std::max(1, s.steps), 100.0 * n / std::max(1, s.performed));
  }
}

}  // namespace

void AddWorldCommand(CLI::App& app) {
  struct Options {
    std::string scenario, out;
    int steps = 100;
    int episode = 0;
    uint64_t seed = 1;
    bool surprises = false, json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("world", "random actions in the Bullet desk world, written as experiences (SASAS)");
  cmd->add_option("--scenario", opt->scenario, "a built-in scenario (thesis, tower, balls) or a scenario .json file")
      ->required();
  cmd->add_option("--steps", opt->steps, "number of random actions")
      ->capture_default_str()
      ->check(CLI::Range(0, 10000000));
  cmd->add_option("--seed", opt->seed, "seed of the actions and the motion noise")->capture_default_str();
  cmd->add_option("--episode-length", opt->episode, "start again from the scenario every this many steps (0: never)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", opt->out, "directory for experiences.dat and symbols.dat")->required();
  cmd->add_flag("--surprises", opt->surprises, "print how often each kind of surprise happened");
  cmd->add_flag("--json", opt->json, "print the summary as JSON");
  cmd->callback([opt]() {
    const desk::ScenarioDescription scenario = OrExit(api::LoadScenario(opt->scenario));
    std::unique_ptr<desk::DeskWorld> world = OrExit(desk::DeskWorld::Create(scenario, desk::DeskVocabulary()));
    std::error_code ec;
    std::filesystem::create_directories(opt->out, ec);
    if (ec) throw Exit{kExitFailure, "cannot create '" + opt->out + "': " + ec.message()};

    Rng rng(opt->seed);
    RunSummary s;
    std::vector<Experience> experiences;
    experiences.reserve(static_cast<size_t>(opt->steps));
    for (int t = 0; t < opt->steps; ++t) {
      if (opt->episode > 0 && t > 0 && t % opt->episode == 0) world->Reset();
      const GroundAtom action = world->RandomAction(rng);
      const auto t0 = std::chrono::steady_clock::now();
      experiences.push_back(OrExit(world->Step(action, rng), kExitFailure));
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const desk::StepReport& r = world->last_step();
      s.wall_ms.push_back(ms);
      if (r.performed) s.performed_wall_ms.push_back(ms);
      auto& counts = s.by_action[world->vocabulary().at(action.symbol).name];
      ++counts.first;
      counts.second += r.performed;
      ++s.steps;
      s.performed += r.performed;
      s.unsettled += !r.settled;
      s.simulated_seconds += r.simulated_seconds;
      for (int k = 0; k < desk::kNumSurprises; ++k)
        s.surprises[static_cast<size_t>(k)] += r.surprises[static_cast<size_t>(k)];
    }
    WriteTextFile(opt->out + "/experiences.dat", prada::WriteExperiences(world->vocabulary(), experiences));
    WriteTextFile(opt->out + "/symbols.dat", std::string(desk::DeskSymbolsText()));
    char hash[32];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(world->configuration().Hash()));
    if (opt->json) {
      api::Json surprises = api::Json::object();
      for (int k = 0; k < desk::kNumSurprises; ++k) {
        surprises[desk::SurpriseName(static_cast<desk::Surprise>(k))] = s.surprises[static_cast<size_t>(k)];
      }
      const api::Json j = {{"scenario", scenario.name},
                           {"steps", s.steps},
                           {"seed", opt->seed},
                           {"performed", s.performed},
                           {"unsettled", s.unsettled},
                           {"simulated_seconds", s.simulated_seconds},
                           {"median_ms_per_action", Median(s.wall_ms)},
                           {"median_ms_per_performed_action", Median(s.performed_wall_ms)},
                           {"pose_hash", hash},
                           {"surprises", surprises},
                           {"experiences", opt->out + "/experiences.dat"},
                           {"symbols", opt->out + "/symbols.dat"}};
      std::printf("%s\n", j.dump().c_str());
      return;
    }
    std::printf("wrote %d experiences to %s/experiences.dat and the symbols to %s/symbols.dat\n", s.steps,
                opt->out.c_str(), opt->out.c_str());
    std::printf("%d actions performed (%d could not work), %.1f s simulated, %d hit the settle limit\n", s.performed,
                s.steps - s.performed, s.simulated_seconds, s.unsettled);
    std::printf("median wall time per action %.2f ms, per performed action %.2f ms; final pose hash %s\n",
                Median(s.wall_ms), Median(s.performed_wall_ms), hash);
    if (opt->surprises) PrintSurprises(s);
  });
}

}  // namespace rulelab::cli
