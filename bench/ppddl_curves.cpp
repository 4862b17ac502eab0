// Learning curves on the PPDDL worlds (docs/planning.md, "PPDDL worlds"): the variational
// distance between the rules learned from N random experiences and the imported true model.
//
//   ppddl_curves [--runs 10] [--steps 500] [--episode 50] [--test 1000] [--setting batch]
//                [--problem p01] [--csv out.csv] [world ...]
//
// Each run draws one trajectory of `steps` random actions (uniform over the action symbols,
// each argument uniform over the objects, as RulesWorld::RandomAction), starting again from
// the problem's initial state every `episode` steps; the learner sees its first N experiences
// at each checkpoint N. The test pairs are the (state, action) pairs of `test` further random
// steps (one fixed set per world, drawn the same way with another seed). Printed per
// checkpoint: the mean and standard deviation over runs of the mean variational distance on
// all test pairs and on those whose action the true model lets change something (its
// precondition holds), and the mean number of rules learned.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "engine/learn/learner.h"
#include "engine/logic/prediction.h"
#include "engine/world/ppddl_world.h"

namespace {

using namespace rulelab;

std::vector<Experience> Sample(const RulesWorldDescription& d, int steps, int episode, uint64_t seed) {
  RulesWorld world(d);
  Rng rng(seed);
  std::vector<Experience> out;
  for (int t = 0; t < steps; ++t) {
    if (episode > 0 && t % episode == 0) world.Reset();
    auto e = world.Step(world.RandomAction(rng), rng);
    if (!e.ok()) {
      std::fprintf(stderr, "step failed: %s\n", e.error().message().c_str());
      std::exit(1);
    }
    out.push_back(std::move(e).value());
  }
  return out;
}

struct Point {
  double vd = 0, vd_applicable = 0, rules = 0, seconds = 0;
};

}  // namespace

int main(int argc, char** argv) {
  int runs = 10, steps = 500, episode = 50, test_pairs = 1000;
  std::string setting = "batch", problem = "p01", csv;
  std::vector<std::string> worlds;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--runs") runs = std::atoi(next().c_str());
    else if (a == "--steps") steps = std::atoi(next().c_str());
    else if (a == "--episode") episode = std::atoi(next().c_str());
    else if (a == "--test") test_pairs = std::atoi(next().c_str());
    else if (a == "--setting") setting = next();
    else if (a == "--problem") problem = next();
    else if (a == "--csv") csv = next();
    else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    } else {
      worlds.push_back(a);
    }
  }
  if (worlds.empty()) worlds = {"exploding-blocksworld", "triangle-tireworld", "slippery-gripper"};
  const auto mode = learn::ParseSetting(setting);
  if (!mode || runs < 1 || steps < 1 || test_pairs < 1) {
    std::fprintf(stderr, "bad --setting, --runs, --steps or --test\n");
    return 2;
  }
  std::vector<int> checkpoints;
  for (int n : {10, 25, 50, 100, 150, 200, 300, 400, 500, 750, 1000, 2000}) {
    if (n < steps) checkpoints.push_back(n);
  }
  checkpoints.push_back(steps);
  std::ofstream out;
  if (!csv.empty()) {
    out.open(csv);
    out << "world,run,experiences,vd,vd_applicable,rules,seconds\n";
  }
  for (const std::string& world : worlds) {
    const std::string dir = std::string(RULELAB_SOURCE_DIR) + "/data/worlds/" + world + "/";
    auto loaded = LoadPpddlWorld(dir + "domain.pddl", dir + problem + ".pddl");
    if (!loaded.ok()) {
      std::fprintf(stderr, "%s\n", loaded.error().message().c_str());
      return 1;
    }
    const RulesWorldDescription& truth = loaded.value().description;
    const Vocabulary& v = *truth.vocabulary;
    const std::vector<Experience> test = Sample(truth, test_pairs, episode, 999);
    std::vector<Experience> applicable;  // the test pairs where the true model has a rule
    for (const Experience& e : test) {
      if (Predict(v, truth.rules, e.pre, e.action).value().rule >= 0) applicable.push_back(e);
    }
    std::vector<std::vector<Point>> points(checkpoints.size(), std::vector<Point>(static_cast<size_t>(runs)));
    for (int r = 0; r < runs; ++r) {
      const std::vector<Experience> train = Sample(truth, steps, episode, 1000 + static_cast<uint64_t>(r));
      learn::LearnerParameters p;
      p.mode = mode->first;
      p.reduction = mode->second;
      p.seed = 1 + static_cast<uint64_t>(r);
      learn::Learner learner(v, p);
      size_t fed = 0;
      double seconds = 0;
      for (size_t c = 0; c < checkpoints.size(); ++c) {
        const auto t0 = std::chrono::steady_clock::now();
        // Batch learning after Update equals Fit on the same experiences (learner.h), so one
        // Fit per checkpoint gives the batch curve; the incremental modes see every step.
        if (p.mode == learn::LearningMode::kBatch) {
          std::vector<Experience> prefix(train.begin(), train.begin() + checkpoints[c]);
          if (!learner.Fit(prefix).ok()) return 1;
        } else {
          for (; fed < static_cast<size_t>(checkpoints[c]); ++fed) {
            if (!learner.Update(train[fed]).ok()) return 1;
          }
        }
        seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const RuleSet learned = learner.rules();
        Point& pt = points[c][static_cast<size_t>(r)];
        pt.vd = MeanVariationalDistance(v, truth.rules, learned, test).value();
        pt.vd_applicable = MeanVariationalDistance(v, truth.rules, learned, applicable).value();
        pt.rules = static_cast<double>(learned.rules.size());
        pt.seconds = seconds;
        if (out) {
          out << world << "," << r << "," << checkpoints[c] << "," << pt.vd << "," << pt.vd_applicable << ","
              << learned.rules.size() << "," << seconds << "\n";
        }
      }
    }
    std::printf("\n%s/%s: %zu true rules, %zu objects; %d runs, setting %s; %zu test pairs, %zu of them applicable\n",
                world.c_str(), problem.c_str(), truth.rules.rules.size(), truth.initial.objects().size(), runs,
                setting.c_str(), test.size(), applicable.size());
    std::printf("| experiences | VD, all pairs | VD, applicable pairs | rules learned | learning s (cumulative) |\n");
    std::printf("|---:|---:|---:|---:|---:|\n");
    for (size_t c = 0; c < checkpoints.size(); ++c) {
      auto stat = [&](double Point::*field, double& sd) {
        double sum = 0, sum2 = 0;
        for (const Point& pt : points[c]) {
          sum += pt.*field;
          sum2 += (pt.*field) * (pt.*field);
        }
        const double n = static_cast<double>(runs);
        sd = n > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1))) : 0;
        return sum / n;
      };
      double sd_vd, sd_app, sd_rules, sd_s;
      const double vd = stat(&Point::vd, sd_vd), app = stat(&Point::vd_applicable, sd_app);
      const double rules = stat(&Point::rules, sd_rules), s = stat(&Point::seconds, sd_s);
      std::printf("| %d | %.4f ± %.4f | %.4f ± %.4f | %.1f | %.2f |\n", checkpoints[c], vd, sd_vd, app, sd_app, rules, s);
    }
    std::fflush(stdout);
  }
  return 0;
}
