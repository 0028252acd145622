// `wingman train`: one stage, the whole 1v1 schedule, or the multi-UAV turns.
#pragma once

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/command.h"
#include "dist/communicator.h"

namespace wingman::cli {

/// The bait multi-UAV stages fly beside the roles when --bait is not given.
inline constexpr const char* kDefaultBaitModel = "models/bait.pt";

struct TrainOptions {
  std::filesystem::path config;
  std::vector<std::string> overrides;
  std::string stage;   // empty: the whole 1v1 schedule; "multi": every multi-UAV turn
  std::string recipe;  // non-empty: every stage of this recipe (cli/recipe.h), from random weights
  std::filesystem::path out = "runs/train";
  std::filesystem::path init;  // start the (first) stage from this model
  // multi-UAV stages: the models each role starts from (trained) or flies (frozen)
  std::filesystem::path pursuit = "models/pursuit.pt";
  std::filesystem::path bait;  // empty: kDefaultBaitModel beside the roles; flown by no red without them
  bool resume = false;
  bool retrain_changed = false;  // --retrain-changed (a recipe, with --resume): retrain what other settings change
  bool force = false;            // --force: move an earlier run's files aside (io::RunFolder)
  std::vector<std::string> command_line;  // the arguments after the program, for the run manifest
  dist::Communicator* comm = nullptr;     // the ranks of an MPI job (null: one process)
};

/// `wingman model init`: a network with the settings' seeded random weights and no
/// training, as a model file (the ablation "what the training adds").
struct InitModelOptions {
  std::filesystem::path config;
  std::vector<std::string> overrides;
  std::string role = "pursuit";
  std::filesystem::path out;
  bool force = false;  // replace an existing file
};

/// Writes options.out (atomically; an existing file only with force). Returns 0.
int InitModel(const InitModelOptions& options);

/// Set by SIGINT and SIGTERM: the running stage saves a checkpoint and returns.
std::atomic<bool>& TrainInterrupt();
/// Routes SIGINT and SIGTERM to TrainInterrupt().
void InstallInterruptHandlers();
/// 128 + the signal that set TrainInterrupt() (130 for SIGINT, 143 for SIGTERM).
int InterruptedExitCode();

/// Returns 0 when done, InterruptedExitCode() when interrupted (after saving a
/// checkpoint). With options.recipe, runs the recipe (RunRecipe).
int Train(const TrainOptions& options);

/// Declares `wingman train` on `app` (it runs as an MPI job too).
Command DeclareTrainCommand(CLI::App& app, const CommandContext& context);

}  // namespace wingman::cli
