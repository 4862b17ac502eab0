// The rulelab subcommands; each Add*Command registers one on the application.
#pragma once

#include <CLI/CLI.hpp>

namespace rulelab::cli {

void AddScoreCommand(CLI::App& app);
void AddCheckCommand(CLI::App& app);
void AddLearnCommand(CLI::App& app);
void AddEvaluateCommand(CLI::App& app);
void AddSimulateCommand(CLI::App& app);
void AddExperimentCommand(CLI::App& app);
void AddSweepCommand(CLI::App& app);
void AddWorldCommand(CLI::App& app);
void AddServeCommand(CLI::App& app);
void AddRenderCommand(CLI::App& app);
void AddExportCommand(CLI::App& app);
void AddPlanCommand(CLI::App& app);
void AddSolveCommand(CLI::App& app);

}  // namespace rulelab::cli
