// The planner's command-line options, shared by `rulelab plan`, `rulelab solve` and
// `rulelab experiment --evaluate plan:...` (defined in plan_commands.cpp).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "engine/plan/planner.h"

namespace rulelab::cli {

struct PlanOptions {
  std::string planner = "prada";
  plan::PlannerParameters params;
};

// --planner, --horizon, --discount, --samples | --budget-ms, --threads and the planners' own
// parameters, written into `o` (which must outlive the command's callback). Returns the options.
std::vector<CLI::Option*> AddPlannerOptions(CLI::App* cmd, PlanOptions& o);
// The parameters the options give; exits with a clear message when one is out of range.
plan::PlannerParameters Parameters(const PlanOptions& o);

}  // namespace rulelab::cli
