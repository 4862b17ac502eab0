// rulelab: learn probabilistic relational world models (Pasula et al. 2007) from the command
// line. `rulelab --help` lists the subcommands.
#include <cstdio>

#include "cli/commands.h"
#include "cli/common.h"

int main(int argc, char** argv) {
  CLI::App app{"rulelab: learning noisy indeterministic deictic rules (Pasula et al. 2007)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "rulelab 0.1.0");
  rulelab::cli::AddScoreCommand(app);
  rulelab::cli::AddCheckCommand(app);
  rulelab::cli::AddLearnCommand(app);
  rulelab::cli::AddEvaluateCommand(app);
  rulelab::cli::AddSimulateCommand(app);
  rulelab::cli::AddExperimentCommand(app);
  rulelab::cli::AddSweepCommand(app);
  rulelab::cli::AddWorldCommand(app);
  rulelab::cli::AddServeCommand(app);
  rulelab::cli::AddRenderCommand(app);
  rulelab::cli::AddExportCommand(app);
  rulelab::cli::AddPlanCommand(app);
  rulelab::cli::AddSolveCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : rulelab::cli::kExitBadInput;
  } catch (const rulelab::cli::Exit& e) {
    std::fprintf(stderr, "rulelab: %s\n", e.message.c_str());
    return e.code;
  }
  return 0;
}
