// A sweep's pieces (engine/experiment/sweep.h, sweep_scheduler.h): a run's records survive
// their text exactly; the store counts a pair done only once its file is whole, and refuses
// another sweep's directory; the scheduler runs every pair exactly once over threads and
// (in-process) ranks, and reports a failing pair.
#include <gtest/gtest.h>

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "engine/experiment/sweep.h"
#include "engine/experiment/sweep_scheduler.h"
#include "engine/world/rules_world.h"
#include "rules_world_support.h"

namespace rulelab {
namespace {

ExperimentSpec SmallSpec() {
  ExperimentSpec spec;
  spec.settings = {"batch", "incremental+exact"};
  spec.runs = 3;
  spec.steps = 12;
  spec.seed = 5;
  spec.held_out = {.trajectories = 2, .steps = 5, .every = 4};
  PlanningEvaluationSpec e;
  e.task = "tower:3";
  e.every = 6;
  e.episodes = 2;
  e.max_steps = 6;
  e.planner.samples = 30;
  spec.evaluate = e;
  return spec;
}

TEST(Sweep, RunRecordsReadBackExactlyAndAssembleAsRunExperiment) {
  const ExperimentSpec spec = SmallSpec();
  const WorldFactory factory = SlipperyFactory();
  auto whole = RunExperiment(spec, factory, nullptr);
  ASSERT_TRUE(whole.ok()) << whole.error().message();
  auto context = MakeExperimentContext(spec, factory);
  ASSERT_TRUE(context.ok());
  std::vector<RunRecords> runs;
  for (int r = spec.runs; r-- > 0;) {  // in reverse: the order runs come in does not matter
    auto one = RunExperimentRun(spec, factory, *context, r);
    ASSERT_TRUE(one.ok()) << one.error().message();
    const std::string text = RunRecordsText(*one);
    auto back = ParseRunRecords(text, spec);
    ASSERT_TRUE(back.ok()) << back.error().message();
    EXPECT_EQ(RunRecordsText(*back), text);
    ASSERT_EQ(back->steps.size(), one->steps.size());
    for (size_t i = 0; i < one->steps.size(); ++i) {
      EXPECT_EQ(back->steps[i].score, one->steps[i].score);  // bit for bit
      EXPECT_EQ(back->steps[i].held_out_log_likelihood, one->steps[i].held_out_log_likelihood);
      EXPECT_EQ(back->steps[i].variational_distance, one->steps[i].variational_distance);
    }
    runs.push_back(std::move(back).value());
  }
  const ExperimentResult assembled = AssembleExperiment(spec, std::move(runs));
  ASSERT_EQ(assembled.records.size(), whole->records.size());
  for (size_t i = 0; i < assembled.records.size(); ++i) {
    const StepRecord &a = assembled.records[i], &b = whole->records[i];
    EXPECT_EQ(std::tie(a.setting, a.run, a.step, a.score, a.experiences_stored, a.rules),
              std::tie(b.setting, b.run, b.step, b.score, b.experiences_stored, b.rules));
    EXPECT_EQ(a.held_out_log_likelihood, b.held_out_log_likelihood);
  }
  ASSERT_EQ(assembled.planning.size(), whole->planning.size());
  ASSERT_FALSE(assembled.planning.empty());
  for (size_t i = 0; i < assembled.planning.size(); ++i) {
    const PlanningRecord &a = assembled.planning[i], &b = whole->planning[i];
    EXPECT_EQ(std::tie(a.setting, a.run, a.step, a.successes, a.mean_steps, a.decisions),
              std::tie(b.setting, b.run, b.step, b.successes, b.mean_steps, b.decisions));
  }
}

TEST(Sweep, TornOrForeignRunTextIsRefused) {
  ExperimentSpec spec = SmallSpec();
  RunRecords r;
  r.run = 1;
  r.steps.push_back({.setting = 1, .run = 1, .step = 3, .score = -2.5});
  const std::string text = RunRecordsText(r);
  ASSERT_TRUE(ParseRunRecords(text, spec).ok());
  EXPECT_FALSE(ParseRunRecords(text.substr(0, text.size() - 4), spec).ok());  // no "end"
  EXPECT_FALSE(ParseRunRecords(text.substr(0, text.size() - 1), spec).ok());  // no last newline
  EXPECT_FALSE(ParseRunRecords("", spec).ok());
  spec.settings = {"batch"};  // setting 1 is out of range
  auto bad = ParseRunRecords(text, spec);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message().find("line 2"), std::string::npos) << bad.error().message();
}

class TempDir {
 public:
  TempDir() {
    char name[] = "/tmp/rulelab_sweep_test_XXXXXX";
    path_ = mkdtemp(name);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

TEST(Sweep, StoreCountsWholeFilesOnlyAndRefusesAnotherSweep) {
  TempDir tmp;
  const std::string dir = tmp.path() + "/out";
  {
    SweepStore store(dir, {2, 3});
    ASSERT_TRUE(store.Open("manifest A\n").ok());
    ASSERT_TRUE(store.Put(1, 2, "text").ok());
    EXPECT_TRUE(store.Done(1, 2));
    EXPECT_EQ(store.RunsDone(1), 1);
  }
  // A writer killed before its rename leaves a temporary file: not done, and removed.
  const std::string torn = dir + "/cell-0000/runs/run-000001.txt.tmp";
  std::ofstream(torn) << "s 0 1";
  SweepStore again(dir, {2, 3});
  ASSERT_TRUE(again.Open("manifest A\n").ok());
  EXPECT_TRUE(again.Done(1, 2));
  EXPECT_FALSE(again.Done(0, 1));
  EXPECT_EQ(again.RunsDone(0), 0);
  EXPECT_FALSE(std::filesystem::exists(torn));
  SweepStore other(dir, {2, 3});
  auto refused = other.Open("manifest B\n");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message().find("describes another sweep"), std::string::npos);
}

// Ranks as threads of one process: a mailbox per rank.
class Loopback {
 public:
  explicit Loopback(int size) : boxes_(static_cast<size_t>(size)) {}
  class Endpoint : public Messenger {
   public:
    Endpoint(Loopback& net, int rank) : net_(net), rank_(rank) {}
    int rank() const override { return rank_; }
    int size() const override { return static_cast<int>(net_.boxes_.size()); }
    Status Send(int to, int tag, std::string_view bytes) override {
      std::lock_guard<std::mutex> lock(net_.mutex_);
      net_.boxes_[static_cast<size_t>(to)].push_back({rank_, tag, std::string(bytes)});
      net_.changed_.notify_all();
      return Status::Ok();
    }
    Result<std::optional<Message>> Poll() override {
      std::lock_guard<std::mutex> lock(net_.mutex_);
      auto& box = net_.boxes_[static_cast<size_t>(rank_)];
      if (box.empty()) return std::optional<Message>();
      Message m = box.front();
      box.pop_front();
      return std::optional<Message>(std::move(m));
    }
    Result<Message> Receive(int) override {
      std::unique_lock<std::mutex> lock(net_.mutex_);
      auto& box = net_.boxes_[static_cast<size_t>(rank_)];
      net_.changed_.wait(lock, [&]() { return !box.empty(); });
      Message m = box.front();
      box.pop_front();
      return m;
    }

   private:
    Loopback& net_;
    int rank_;
  };

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::deque<Messenger::Message>> boxes_;
};

TEST(SweepScheduler, EveryPairRunsOnceOverThreadsAndRanks) {
  std::vector<SweepPair> todo;
  for (int c = 0; c < 5; ++c) {
    for (int r = 0; r < 7; ++r) todo.push_back({c, r});
  }
  std::mutex mutex;
  std::multiset<std::pair<int, int>> ran;
  const SweepPairRunner run = [&](SweepPair p) -> Result<std::string> {
    {
      std::lock_guard<std::mutex> lock(mutex);
      ran.insert({p.cell, p.run});
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2 + (p.run % 3)));  // runs differ in length
    return "cell " + std::to_string(p.cell) + " run " + std::to_string(p.run);
  };
  Loopback net(3);
  Loopback::Endpoint zero(net, 0), one(net, 1), two(net, 2);
  std::thread w1([&]() { EXPECT_TRUE(WorkSweep(one, run).ok()); });
  std::thread w2([&]() { EXPECT_TRUE(WorkSweep(two, run).ok()); });
  std::map<std::pair<int, int>, std::string> stored;
  auto tally = CoordinateSweep(todo, 2, run,
                               [&](SweepPair p, const std::string& text) {
                                 EXPECT_TRUE(stored.emplace(std::make_pair(p.cell, p.run), text).second);
                                 return Status::Ok();
                               },
                               &zero);
  w1.join();
  w2.join();
  ASSERT_TRUE(tally.ok()) << tally.error().message();
  EXPECT_EQ(tally->pairs, 35);
  EXPECT_GT(tally->remote_pairs, 0);
  EXPECT_LT(tally->remote_pairs, 35);
  EXPECT_EQ(ran.size(), 35u);
  EXPECT_EQ(stored.size(), 35u);
  for (const auto& [pair, text] : stored) {
    EXPECT_EQ(ran.count(pair), 1u);
    EXPECT_EQ(text, "cell " + std::to_string(pair.first) + " run " + std::to_string(pair.second));
  }
}

TEST(SweepScheduler, AFailingPairStopsTheSweepNamingIt) {
  std::vector<SweepPair> todo;
  for (int r = 0; r < 20; ++r) todo.push_back({0, r});
  int stored = 0;
  auto tally = CoordinateSweep(
      todo, 2,
      [](SweepPair p) -> Result<std::string> {
        if (p.run == 4) return Error::Io("disk full");
        return std::string("ok");
      },
      [&](SweepPair, const std::string&) {
        ++stored;
        return Status::Ok();
      },
      nullptr);
  ASSERT_FALSE(tally.ok());
  EXPECT_EQ(tally.error().message(), "cell 0, run 4: disk full");
  EXPECT_LT(stored, 20);
}

}  // namespace
}  // namespace rulelab
