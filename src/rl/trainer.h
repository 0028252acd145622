// MEADDQN training of one stage of the schedule: N environments stepped by an
// actor thread with batched inference and per-environment exploration, one
// shared (prioritized) replay buffer, and a learner updating concurrently at an
// enforced ratio of updates to environment steps.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "config/config.h"
#include "dist/communicator.h"
#include "rl/duel_env.h"
#include "rl/stage_files.h"
#include "sim/scenario.h"

namespace wingman::rl {

/// One stage of the schedule, e.g. "pursuit-circle" or "multi-bait-1".
struct StageSpec {
  std::string name;
  Role role = Role::kPursuit;
  Opponent opponent = Opponent::kStraight;
  std::int64_t env_steps = 0;
  /// Multi-UAV stages: the scenarios drawn per episode against the matrix game,
  /// the other role flying the frozen partner model. Empty: the 1v1 duel.
  std::vector<sim::Scenario> scenarios;
};

/// The whole 1v1 schedule in order: pursuit vs straight, circle, random, mixed,
/// matrix; then bait the same way.
std::vector<StageSpec> OneVsOneSchedule(const config::ScheduleConfig& schedule);
/// The multi-UAV schedule (paper V-C): multi_rounds rounds of a pursuit turn then
/// a bait turn, "multi-pursuit-1", "multi-bait-1", ...; bait turns leave out the
/// scenarios where no UAV baits (1vM, Nv1).
std::vector<StageSpec> MultiSchedule(const config::ScheduleConfig& schedule);
/// The stage called `name` (a 1v1 stage, or one multi-UAV turn "multi-pursuit" /
/// "multi-bait"); throws std::invalid_argument listing the stages.
StageSpec FindStage(const std::string& name, const config::ScheduleConfig& schedule);

struct StageOptions {
  std::filesystem::path out;                     // the stage's directory
  std::filesystem::path init_model;              // start from these weights (empty: random)
  std::filesystem::path partner_model;           // multi-UAV stages: the frozen policy of the other role
  bool resume = false;                           // continue from out/checkpoint
  const std::atomic<bool>* interrupt = nullptr;  // set (e.g. by Ctrl-C) to save and stop
  /// The ranks of a data-parallel job (null: one process). Each rank runs its
  /// actor (its slice of learner.environments per rank) and replay shard, takes
  /// its share of every batch and the same optimizer step; stage.env_steps and
  /// the update ratio count over the whole job; rank 0 writes every file, and
  /// every rank reads `out` (one machine, or a shared filesystem).
  dist::Communicator* comm = nullptr;
};

struct StageResult {
  bool completed = false;  // false: interrupted, checkpoint saved
  std::int64_t env_steps = 0;
  std::int64_t updates = 0;
  std::int64_t episodes = 0;
  double wall_s = 0.0;
  double mean_reward_last100 = 0.0;
  double win_rate_last100 = 0.0;
  std::filesystem::path model;  // out/model.pt
};

/// Trains one stage (every rank of options.comm calls it); writes out/metrics.csv, out/reward_curve.png, out/model.pt,
/// out/summary.json, out/config.toml and checkpoints under out/checkpoint.
StageResult TrainStage(const config::Settings& settings, const StageSpec& stage, const StageOptions& options);

/// The stage's reward curve (paper Figs. 6-8) from its metrics.csv.
void PlotRewardCurve(const std::filesystem::path& metrics_csv, const std::filesystem::path& png,
                     const std::string& title);

/// Ape-X exploration of environment i of n: base^(1 + exponent i / (n - 1)).
double EnvironmentEpsilon(const config::LearnerConfig& config, int i, int n);

}  // namespace wingman::rl
