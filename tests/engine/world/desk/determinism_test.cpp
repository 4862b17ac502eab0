// Determinism (docs/design.md §4.7): the same scenario, seed and actions give identical poses, bit for
// bit: two worlds side by side, a world against itself after Reset, and across processes (the
// built `rulelab world` run twice against this process).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>

#include "desk_test_support.h"

#ifndef RULELAB_CLI
#error "RULELAB_CLI must name the built rulelab program (set in tests/engine/world/desk/CMakeLists.txt)"
#endif

namespace rulelab::desk {
namespace {

using namespace testing;

// The configuration hash after each of `steps` random actions from `seed`.
std::vector<uint64_t> HashesOfRandomRun(DeskWorld& world, uint64_t seed, int steps) {
  Rng rng(seed);
  std::vector<uint64_t> hashes;
  for (int t = 0; t < steps; ++t) {
    auto e = world.Step(world.RandomAction(rng), rng);
    EXPECT_TRUE(e.ok());
    hashes.push_back(world.configuration().Hash());
  }
  return hashes;
}

TEST(DeskDeterminismTest, TwoWorldsStepIdentically) {
  const ScenarioDescription d = MustLoad("thesis");
  auto a = MustCreate(d), b = MustCreate(d);
  Rng ra(11), rb(11);
  int performed = 0;
  for (int t = 0; t < 100; ++t) {
    const GroundAtom action = a->RandomAction(ra);
    ASSERT_EQ(action, b->RandomAction(rb));
    ASSERT_OK_AND_ASSIGN(Experience ea, a->Step(action, ra));
    ASSERT_OK_AND_ASSIGN(Experience eb, b->Step(action, rb));
    ASSERT_EQ(a->configuration(), b->configuration()) << "step " << t;
    ASSERT_EQ(ea, eb) << "step " << t;
    performed += a->last_step().performed;
  }
  EXPECT_GT(performed, 20);  // the run did move things
}

TEST(DeskDeterminismTest, AResetWorldRepeatsItself) {
  auto w = MustCreate(MustLoad("thesis"));
  const auto first = HashesOfRandomRun(*w, 5, 100);
  w->Reset();
  EXPECT_EQ(HashesOfRandomRun(*w, 5, 100), first);
  w->Reset();
  EXPECT_NE(HashesOfRandomRun(*w, 6, 100), first);  // and another seed gives another run
}

// Runs the command line and returns its standard output.
std::string Capture(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  pclose(pipe);
  return out;
}

TEST(DeskDeterminismTest, ProcessesAgreeWithEachOtherAndWithThisOne) {
  auto w = MustCreate(MustLoad("thesis"));
  Rng rng(7);
  for (int t = 0; t < 100; ++t) ASSERT_OK(w->Step(w->RandomAction(rng), rng));
  char expected[32];
  std::snprintf(expected, sizeof expected, "%016llx", static_cast<unsigned long long>(w->configuration().Hash()));

  const auto dir = std::filesystem::temp_directory_path() / ("rulelab_desk_determinism_" + std::to_string(getpid()));
  std::string outputs[2];
  for (int k = 0; k < 2; ++k) {
    const std::string out = (dir / std::to_string(k)).string();
    const std::string json =
        Capture(std::string(RULELAB_CLI) + " world --scenario thesis --steps 100 --seed 7 --out " + out + " --json");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(json, m, std::regex("\"pose_hash\":\"([0-9a-f]{16})\""))) << json;
    EXPECT_EQ(m[1].str(), expected) << "process " << k;
    std::ifstream in(out + "/experiences.dat");
    outputs[k].assign(std::istreambuf_iterator<char>(in), {});
  }
  EXPECT_FALSE(outputs[0].empty());
  EXPECT_EQ(outputs[0], outputs[1]);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rulelab::desk
