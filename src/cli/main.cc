// wingman: the command-line entry point. Each command is declared in its own file
// (cli/command.h); this joins an MPI job when started by mpirun, parses, and runs
// the command that parsed.
#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "cli/command.h"
#include "cli/config_command.h"
#include "cli/eval.h"
#include "cli/ladder.h"
#include "cli/model_command.h"
#include "cli/simulate.h"
#include "dist/mpi.h"
#include "sim/rollout_kernels.h"
#ifdef WINGMAN_WITH_TORCH
#include "cli/compare.h"
#include "cli/train.h"
#endif

namespace {

// Two spinning OpenMP pools (the learner's and the actors') fight on a small
// machine; a passive wait policy must be in the environment before libgomp
// starts, so training re-executes itself once with it set.
void PassiveOpenMpForTraining(char** argv, int argc) {
  if (argc > 1 && (std::string(argv[1]) == "train" || std::string(argv[1]) == "compare") &&
      std::getenv("OMP_WAIT_POLICY") == nullptr) {
    setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
    execv("/proc/self/exe", argv);  // returns only on failure: then run as we are
  }
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = wingman::cli;
  PassiveOpenMpForTraining(argv, argc);
  spdlog::set_default_logger(spdlog::stderr_color_mt("wingman"));
  spdlog::set_pattern("[%H:%M:%S] %v");
  // a rank of an MPI job (started by mpirun) joins it here; otherwise one process
  cli::CommandContext context;
  try {
    wingman::sim::ActiveRolloutKernel();  // a bad WINGMAN_SIMD stops here, before any work
    context.world = &wingman::dist::JoinJob(&argc, &argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wingman: error: %s\n", e.what());
    return 1;
  }
  if (!context.world->root()) spdlog::set_level(spdlog::level::warn);  // rank 0 reports progress
  context.command_line.assign(argv + 1, argv + argc);

  CLI::App app{"Wingman: multi-UAV pursuit-evasion games with deep reinforcement learning"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "wingman 0.1.0");
  app.footer(
      "Exit codes: 0 done; 1 an error; 2 a usage error, or an output folder refused (it holds another run: "
      "see --resume, --force); 75 the output folder is in use by another run; 128 + N a training stopped by "
      "signal N (130 SIGINT, 143 SIGTERM) after saving its checkpoint (--resume continues it). "
      "Output folders, locks and manifests: docs/run-folders.md\n");
  std::vector<cli::Command> commands = {
      cli::DeclareSimulateCommand(app, context), cli::DeclareEvalCommand(app, context),
      cli::DeclareLadderCommand(app, context),   cli::DeclareConfigCommand(app, context),
      cli::DeclareModelCommand(app, context),
  };
#ifdef WINGMAN_WITH_TORCH
  commands.push_back(cli::DeclareTrainCommand(app, context));
  commands.push_back(cli::DeclareCompareCommand(app, context));
#endif

  std::string names;
  bool known = false;
  for (const cli::Command& command : commands) {
    names += (names.empty() ? "" : ", ") + command.app->get_name();
    known = known || (argc > 1 && command.app->get_name() == argv[1]);
  }
  if (argc > 1 && argv[1][0] != '-' && !known) {
    std::fprintf(stderr, "wingman: error: unknown command '%s': expected one of %s (see wingman --help)\n", argv[1],
                 names.c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "wingman: error: %s (see wingman --help)\n", e.what());
    return 2;  // a usage error, whichever CLI11 found (its own codes are 100 and up)
  }
  for (const cli::Command& command : commands) {
    if (!command.app->parsed()) continue;
    if (context.world->size() > 1 && !command.distributable) {
      if (!context.world->root()) return 2;  // rank 0 says it
      std::fprintf(stderr,
                   "wingman: error: only train, eval and ladder run as an MPI job of %d ranks (start %s without "
                   "mpirun)\n",
                   context.world->size(), argv[1]);
      return 2;
    }
    return command.run();
  }
  return 2;
}
