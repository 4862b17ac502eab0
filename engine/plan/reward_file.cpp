#include "engine/plan/reward_file.h"

#include "engine/formats/prada_text.h"

namespace rulelab::plan {

namespace {

constexpr int kLiteralReward = 0;
constexpr int kLiteralListReward = 1;
constexpr int kMaximizeReward = 2;

struct Line {
  size_t index;
  std::string_view text;
};

// The lines that are neither blank nor comments, trimmed.
std::vector<Line> ContentLines(std::string_view text) {
  std::vector<Line> out;
  const auto lines = prada::SplitLines(text);
  for (size_t i = 0; i < lines.size(); ++i) {
    std::string_view l = lines[i];
    const size_t first = l.find_first_not_of(" \t");
    if (first == std::string_view::npos || l[first] == '#') continue;
    const size_t last = l.find_last_not_of(" \t");
    out.push_back({i, l.substr(first, last - first + 1)});
  }
  return out;
}

bool IsInteger(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

}  // namespace

Result<Task> ParseRewardFile(const Vocabulary& v, const State& state, std::string_view text,
                             const std::string& source) {
  std::vector<Line> lines = ContentLines(text);
  if (lines.empty()) return Error::Parse(source + ": empty reward description (expected a reward type 0, 1 or 2)");
  const Line& type_line = lines[0];
  const std::string where = prada::Where(source, type_line.index);
  if (!IsInteger(type_line.text) || type_line.text.size() > 3) {
    return Error::Parse(where + ": expected the reward type (0, 1 or 2), found '" + std::string(type_line.text) + "'");
  }
  const int type = std::stoi(std::string(type_line.text));
  if (type == 3 || type == 4) {
    return Error::Unsupported(where + ": reward type " + std::to_string(type) + " (" +
                              (type == 3 ? "NotTheseStatesReward" : "DisjunctionReward") + ") is not supported");
  }
  if (type != kLiteralReward && type != kLiteralListReward && type != kMaximizeReward) {
    return Error::Parse(where + ": unknown reward type " + std::to_string(type) + " (0, 1 or 2)");
  }
  lines.erase(lines.begin());
  Task task;
  task.name = source;
  if (type == kMaximizeReward) {
    // libPRADA's writer repeats the type after the literal.
    if (lines.size() == 2 && lines[1].text == std::to_string(kMaximizeReward)) lines.pop_back();
    if (lines.size() != 1) return Error::Parse(where + ": a maximise reward names exactly one function atom");
    const std::string at = prada::Where(source, lines[0].index);
    RULELAB_ASSIGN_OR_RETURN(auto raws, prada::ParseLiterals(lines[0].text, at));
    if (raws.size() != 1 || raws[0].negated || !raws[0].op.empty()) {
      return Error::Parse(at + ": expected one function atom such as sum_height()");
    }
    RULELAB_ASSIGN_OR_RETURN(SymbolId id, prada::ResolveSymbol(v, raws[0], at));
    if (!v.at(id).is_function()) return Error::Semantic(at + ": '" + raws[0].name + "' is not a function");
    task.kind = TaskKind::kMaximize;
    task.function.symbol = id;
    task.function.arity = static_cast<uint8_t>(v.at(id).arity);
    for (size_t i = 0; i < raws[0].args.size(); ++i) {
      const auto o = prada::ParseObjectId(raws[0].args[i]);
      if (!o || !state.HasObject(*o)) {
        return Error::Semantic(at + ": '" + raws[0].args[i] + "' is not an object of the state");
      }
      task.function.args[i] = *o;
    }
    return task;
  }
  // libPRADA's writer puts the number of literals first.
  if (type == kLiteralListReward && !lines.empty() && IsInteger(lines[0].text) && lines[0].text.size() < 6 &&
      std::stoul(std::string(lines[0].text)) == lines.size() - 1) {
    lines.erase(lines.begin());
  }
  if (lines.empty()) return Error::Parse(where + ": the reward names no literal");
  std::string goal;
  for (const Line& l : lines) goal += std::string(l.text) + " ";
  auto literals = ParseGoal(v, state, goal);
  if (!literals.ok()) return literals.error().WithContext(source);
  if (type == kLiteralReward && (literals->size() != 1 || !literals.value()[0].positive)) {
    return Error::Parse(where + ": reward type 0 is one positive literal (use type 1 for a list)");
  }
  task.kind = TaskKind::kGoal;
  task.literals = std::move(literals).value();
  return task;
}

Result<Task> ReadRewardFile(const Vocabulary& v, const State& state, const std::string& path) {
  RULELAB_ASSIGN_OR_RETURN(std::string text, prada::ReadFile(path));
  return ParseRewardFile(v, state, text, path);
}

Result<std::string> WriteRewardFile(const Vocabulary& v, const Task& task) {
  std::string out;
  switch (task.kind) {
    case TaskKind::kMaximize:
      out = std::to_string(kMaximizeReward) + "\n# MaximizeReward\n" + rulelab::ToString(v, task.function) + "\n";
      return out;
    case TaskKind::kLiteralReward:
      return Error::Unsupported("a reward per satisfied literal has no libPRADA reward type");
    case TaskKind::kGoal: break;
  }
  if (task.literals.empty()) return Error::InvalidArgument("the goal has no literals");
  const bool single = task.literals.size() == 1 && task.literals[0].positive;
  out = std::to_string(single ? kLiteralReward : kLiteralListReward) + "\n";
  out += single ? "# LiteralReward\n" : "# LiteralListReward\n";
  for (const GoalLiteral& l : task.literals) out += ToString(v, l) + "\n";
  return out;
}

}  // namespace rulelab::plan
