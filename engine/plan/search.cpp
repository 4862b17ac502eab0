#include "engine/plan/search.h"

#include <queue>
#include <tuple>
#include <unordered_map>

namespace rulelab::plan {

namespace {

struct SearchNode {
  State state;
  int parent = -1;
  int action = -1;
  int length = 0;
};

}  // namespace

Result<std::optional<std::vector<int>>> SearchPlan(const GroundModel& m, const BeliefProgram& program,
                                                   const AdditiveHeuristic& h, const State& start, const Task& task,
                                                   int max_expansions, int max_length,
                                                   std::chrono::steady_clock::time_point deadline) {
  std::vector<SearchNode> nodes{{start, -1, -1, 0}};
  std::unordered_map<uint64_t, std::vector<int>> seen{{start.Hash(), {0}}};
  // (parent's h, length, order of generation): the smallest first.
  using Entry = std::tuple<double, int, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  open.emplace(0.0, 0, 0);
  const Vocabulary& v = m.vocabulary();
  const bool timed = deadline != std::chrono::steady_clock::time_point::max();
  for (int expanded = 0; !open.empty() && expanded < max_expansions; ++expanded) {
    if (timed && expanded % 4 == 3 && std::chrono::steady_clock::now() >= deadline) break;
    const int id = std::get<2>(open.top());
    open.pop();
    RULELAB_ASSIGN_OR_RETURN(Facts facts, Facts::Derive(v, nodes[static_cast<size_t>(id)].state));
    if (Satisfied(facts, task)) {
      std::vector<int> plan;
      for (int n = id; nodes[static_cast<size_t>(n)].parent >= 0; n = nodes[static_cast<size_t>(n)].parent) {
        plan.push_back(nodes[static_cast<size_t>(n)].action);
      }
      return std::optional<std::vector<int>>(std::vector<int>(plan.rbegin(), plan.rend()));
    }
    if (nodes[static_cast<size_t>(id)].length >= max_length) continue;
    const double estimate = h.Estimate(program.FromState(nodes[static_cast<size_t>(id)].state));
    if (estimate >= AdditiveHeuristic::kUnreachable) continue;
    for (size_t a = 0; a < m.actions().size(); ++a) {
      const int g = m.CoveringRule(facts, static_cast<int>(a));
      if (g < 0) continue;
      const GroundRule& rule = m.rules()[static_cast<size_t>(g)];
      const Rule& source = m.rule_set().rules[static_cast<size_t>(rule.rule)];
      if (source.outcomes.empty()) continue;
      size_t best = 0;
      for (size_t o = 1; o < source.outcomes.size(); ++o) {
        if (source.outcomes[o].probability > source.outcomes[best].probability) best = o;
      }
      State next = ApplyOutcome(nodes[static_cast<size_t>(id)].state, facts, source.outcomes[best], rule.binding);
      if (next == nodes[static_cast<size_t>(id)].state) continue;
      auto& bucket = seen[next.Hash()];
      bool known = false;
      for (int k : bucket) known = known || nodes[static_cast<size_t>(k)].state == next;
      if (known) continue;
      const int child = static_cast<int>(nodes.size());
      bucket.push_back(child);
      nodes.push_back({std::move(next), id, static_cast<int>(a), nodes[static_cast<size_t>(id)].length + 1});
      open.emplace(estimate, nodes.back().length, child);
    }
  }
  return std::optional<std::vector<int>>();
}

}  // namespace rulelab::plan
