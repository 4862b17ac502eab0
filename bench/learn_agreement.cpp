// Batch against incremental learning (issue 14): the thesis's paired runs (engine/experiment)
// for chosen settings and learner parameters; prints, per setting, the mean score after the
// last step with its spread, the mean learning time per step, and the gap of each setting
// to the first one.
//   build/bench/learn_agreement --world rules:data/worlds/slippery --settings batch,incremental
//       --runs 50 --steps 100 --jobs 2 [--noise flip] [--csv steps.csv] [--set restart_growth=1.25 ...]
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>

#include "api/world_spec.h"
#include "bench/learner_options.h"
#include "engine/experiment/experiment.h"
#include "engine/world/rules_world.h"
#include "engine/worlds/world_factory.h"

int main(int argc, char** argv) {
  using namespace rulelab;
  std::string world = "rules:data/worlds/slippery/symbols.dat,data/worlds/slippery/rules.dat,data/worlds/slippery/state12.dat";
  std::string settings = "batch,incremental";
  std::string csv;    // --csv PATH: every step record (StepsCsv)
  std::string noise;  // --noise world|flip|none: a rules world's noise model
  ExperimentSpec spec;
  spec.runs = 50;
  spec.steps = 100;
  spec.jobs = 2;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--world") world = v;
    else if (a == "--settings") settings = v;
    else if (a == "--runs") spec.runs = std::atoi(v.c_str());
    else if (a == "--steps") spec.steps = std::atoi(v.c_str());
    else if (a == "--jobs") spec.jobs = std::atoi(v.c_str());
    else if (a == "--seed") spec.seed = std::strtoull(v.c_str(), nullptr, 10);
    else if (a == "--csv") csv = v;
    else if (a == "--noise") noise = v;
    else if (a == "--set") {
      if (!bench::ApplyLearnerOption(spec.learner, v)) {
        std::fprintf(stderr, "unknown --set %s\n", v.c_str());
        return 2;
      }
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  spec.settings.clear();
  std::stringstream ss(settings);
  for (std::string s; std::getline(ss, s, ',');) spec.settings.push_back(s);
  Result<WorldSpec> world_spec = api::ParseWorldSpec(world);
  if (world_spec.ok() && !noise.empty()) {
    // A rules world with another noise model than its own.
    auto* rules = std::get_if<RulesWorldSpec>(&world_spec.value());
    const auto model = ParseNoiseModel(noise);
    if (!rules || !model) {
      std::fprintf(stderr, "--noise needs --world rules:... and world|flip|none\n");
      return 2;
    }
    rules->noise = *model;
  }
  Result<WorldFactory> factory =
      world_spec.ok() ? MakeWorldFactory(world_spec.value()) : Result<WorldFactory>(world_spec.error());
  if (!factory.ok()) {
    std::fprintf(stderr, "%s\n", factory.error().message().c_str());
    return 2;
  }
  if (Status s = ValidateSpec(spec); !s.ok()) {
    std::fprintf(stderr, "%s\n", s.error().message().c_str());
    return 2;
  }
  auto result = RunExperiment(spec, factory.value(), nullptr);
  if (!result.ok()) {
    std::fprintf(stderr, "%s\n", result.error().message().c_str());
    return 1;
  }
  if (!csv.empty()) {
    if (FILE* f = std::fopen(csv.c_str(), "w")) {
      std::fputs(StepsCsv(result.value()).c_str(), f);
      std::fclose(f);
    }
  }
  const auto summary = result.value().Summary();
  const size_t last = static_cast<size_t>(spec.steps) - 1;
  const double reference = summary[0][last].mean_score;
  std::printf("%-22s %16s %12s %14s %12s\n", "setting", "score at last", "sd", "ms/step (mean)", "gap to first");
  for (size_t s = 0; s < spec.settings.size(); ++s) {
    double total = 0;
    for (const auto& p : summary[s]) total += p.mean_seconds;
    const SummaryPoint& p = summary[s][last];
    std::printf("%-22s %16.4f %12.2f %14.3f %11.2f%%\n", spec.settings[s].c_str(), p.mean_score, p.sd_score,
                1e3 * total / static_cast<double>(summary[s].size()),
                100 * (p.mean_score - reference) / std::fabs(reference));
  }
  std::printf("%d runs x %d steps in %.1f s wall\n", spec.runs, spec.steps, result.value().seconds);
  return 0;
}
