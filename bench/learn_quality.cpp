// Learner quality on libPRADA's two data sets (issue 14): the score each seed reaches and the
// time a learn takes, for a rule language and a search configuration. Prints one line per
// (data, p_min, seed) and a summary per (data, p_min): median, best and worst score, median time.
//   build/bench/learn_quality --language prada --data desktop --seeds 1-10 [--repeat 5]
//   [--set starts=4 --set threads=2 --set max_tier=1 ...]   (bench/learner_options.h)
// Times are the median of --repeat learns of the same seed (the result is the same each time).
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "engine/formats/prada_experiences.h"
#include "engine/formats/prada_rules.h"
#include "engine/formats/prada_symbols.h"
#include "bench/learner_options.h"
#include "engine/learn/learner.h"

namespace rulelab {
namespace {

struct Data {
  std::string name;
  Vocabulary v;
  std::vector<Experience> experiences;
};

Data Load(const std::string& name, const std::string& symbols, const std::string& data) {
  const std::string base = std::string(RULELAB_SOURCE_DIR) + "/data/libprada/";
  Data d;
  d.name = name;
  d.v = prada::ReadSymbols(base + symbols).value();
  d.experiences = prada::ReadExperiences(d.v, base + data).value().experiences;
  return d;
}

double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0 : n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

}  // namespace
}  // namespace rulelab

int main(int argc, char** argv) {
  using namespace rulelab;
  std::string language = "extended", which = "desktop,scale";
  int first_seed = 1, last_seed = 10, repeat = 3;
  bool verbose = false;
  learn::LearnerParameters base;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* next = i + 1 < argc ? argv[i + 1] : "";
    if (a == "--language") language = next, ++i;
    else if (a == "--data") which = next, ++i;
    else if (a == "--repeat") repeat = std::max(1, std::atoi(next)), ++i;
    else if (a == "--verbose") verbose = true;
    else if (a == "--seeds") {
      if (std::sscanf(next, "%d-%d", &first_seed, &last_seed) == 1) last_seed = first_seed;
      ++i;
    } else if (a == "--set") {
      if (!bench::ApplyLearnerOption(base, next)) {
        std::fprintf(stderr, "unknown --set %s\n", next);
        return 2;
      }
      ++i;
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const auto lang = learn::ParseRuleLanguage(language);
  if (!lang) {
    std::fprintf(stderr, "unknown language %s\n", language.c_str());
    return 2;
  }
  base.operators.language = *lang;
  struct Setting {
    Data data;
    double p_min, p_min_default;
  };
  std::vector<Setting> settings;
  if (which.find("desktop") != std::string::npos) {
    Data d = Load("desktop", "desktop/symbols.dat", "desktop/data.dat");
    settings.push_back({d, 1e-10, 1e-11});
    settings.push_back({d, 1e-8, 1e-9});
  }
  if (which.find("scale") != std::string::npos) {
    settings.push_back({Load("scale", "scale/scaleSymbols.dat", "scale/scaleSamples.dat"), 1e-8, 1e-9});
  }
  for (const Setting& s : settings) {
    std::vector<double> scores, times, cpu_times;
    size_t unreadable = 0;
    for (int seed = first_seed; seed <= last_seed; ++seed) {
      learn::LearnerParameters p = base;
      p.score.p_min = s.p_min;
      p.score.p_min_default = s.p_min_default;
      p.seed = static_cast<uint64_t>(seed);
      std::vector<double> t, cpu;
      double score = 0;
      RuleSet rules;
      for (int r = 0; r < repeat; ++r) {
        learn::Learner learner(s.data.v, p);
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = CpuSeconds();
        if (!learner.Fit(s.data.experiences).ok()) return 1;
        t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        cpu.push_back(CpuSeconds() - c0);
        score = learner.score();
        rules = learner.rules();
      }
      const size_t problems = prada::PradaReaderProblems(s.data.v, rules).size();
      unreadable += problems > 0;
      scores.push_back(score);
      times.push_back(Median(t));
      cpu_times.push_back(Median(cpu));
      std::printf("%-8s p_min %-6g seed %3d  score %12.4f  rules %2zu  %9.2f ms wall %9.2f ms cpu%s\n",
                  s.data.name.c_str(), s.p_min, seed, score, rules.rules.size(), 1e3 * Median(t), 1e3 * Median(cpu),
                  problems ? "  (libPRADA cannot read)" : "");
      if (verbose) std::printf("%s\n", FormatRuleSet(s.data.v, rules).c_str());
    }
    std::printf("== %s p_min %g/%g language %s: median %.4f best %.4f worst %.4f; wall median %.2f ms, max %.2f ms; "
                "cpu median %.2f ms, max %.2f ms; %zu of %zu rule sets libPRADA cannot read\n",
                s.data.name.c_str(), s.p_min, s.p_min_default, language.c_str(), Median(scores),
                *std::max_element(scores.begin(), scores.end()), *std::min_element(scores.begin(), scores.end()),
                1e3 * Median(times), 1e3 * *std::max_element(times.begin(), times.end()), 1e3 * Median(cpu_times),
                1e3 * *std::max_element(cpu_times.begin(), cpu_times.end()), unreadable, scores.size());
  }
  return 0;
}
