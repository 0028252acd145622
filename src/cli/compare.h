// `wingman compare`: DQN, Double DQN, Double DQN + PER and MEADDQN + PER trained
// on the same task with the same seeds and budget (paper Fig. 9): the training
// reward against steps and wall time, and the greedy policy's win rate on
// held-out seeds at evenly spaced snapshots of each run.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "cli/command.h"

namespace wingman::cli {

struct CompareOptions {
  std::filesystem::path config;
  std::vector<std::string> overrides;
  std::string stage = "pursuit-matrix";  // the task
  std::int64_t steps = 0;                // env steps per algorithm (0: the stage's budget)
  std::vector<std::string> algorithms = {"dqn", "double_dqn", "double_dqn_per", "meaddqn_per"};
  std::filesystem::path init;  // start every algorithm from this model (default: random weights)
  std::filesystem::path out = "runs/compare";
  bool resume = false;
  bool force = false;                     // --force: move an earlier run's files aside (io::RunFolder)
  std::vector<std::string> command_line;  // the arguments after the program, for the run manifest
  int seeds = 1;                          // training seeds learner.seed, learner.seed + 1, ...
  int eval_episodes = 100;                // greedy episodes per snapshot (0: no greedy curves)
  std::uint64_t eval_seed = 40001;        // their seeds: eval_seed .. eval_seed + eval_episodes - 1
  int snapshots = 10;                     // greedy points per run (a model saved every steps / snapshots)
};

/// The greedy evaluation of one saved model: the stage's opponent, its time limit.
struct GreedyPoint {
  std::int64_t env_steps = 0;
  double wall_s = 0.0;
  int win = 0, standoff = 0, lose = 0;
};

/// The mean win fraction (of `episodes`) over the seeds' curves at each snapshot
/// period (env steps / `every`: a snapshot taken a few steps late, or after a
/// resume, stays in its period), against the period's steps or the seeds' mean
/// wall time; only periods that every non-empty curve reached.
std::vector<std::pair<double, double>> MeanGreedyCurve(const std::vector<std::vector<GreedyPoint>>& curves,
                                                       bool by_wall, int episodes, std::int64_t every);

int Compare(const CompareOptions& options);

/// Declares `wingman compare` on `app`.
Command DeclareCompareCommand(CLI::App& app, const CommandContext& context);

}  // namespace wingman::cli
