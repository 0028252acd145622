// `wingman eval`: fixed-seed episodes over scenarios and time limits, tallied
// into win/standoff/lose tables (from red's side).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/command.h"
#include "config/config.h"
#include "dist/communicator.h"
#include "sim/events.h"
#include "sim/types.h"

namespace wingman::cli {

/// Bounds of --episodes and --jobs.
inline constexpr int kMaxEpisodes = 1000000;
inline constexpr int kMaxJobs = 256;

struct EvalOptions {
  std::vector<std::string> scenarios = {"1v1"};
  std::string red = "matrix";
  std::string blue = "matrix";
  std::vector<double> time_limits_s = {60.0, 180.0, 300.0};
  int episodes = 100;
  std::uint64_t seed = 1;  // episode k flies seed + k (replay it with simulate --seed)
  int jobs = 0;            // worker threads; 0: one per core
  std::filesystem::path out = "out/eval";
  bool force = false;                     // --force: move an earlier run's files aside (io::RunFolder)
  std::vector<std::string> command_line;  // the arguments after the program, for the run manifest
  std::filesystem::path config;
  std::vector<std::string> overrides;
  /// The ranks of an MPI job (null: one process): rank r plays the episodes
  /// k = r, r + N, ... (in its --jobs threads), rank 0 gathers them and writes
  /// every file, the same bytes as one process writes.
  dist::Communicator* comm = nullptr;
  /// A progress line every tenth of the episodes (compare's many small evals: none).
  bool progress = true;
};

/// One UAV removed during an episode.
struct Removal {
  double t_s = 0.0;
  int victim = -1;  // UAV id
  sim::Team team = sim::Team::kRed;
  int by = -1;  // interceptor or other UAV of a collision; -1 for an airspace exit
  sim::RemovalCause cause = sim::RemovalCause::kAirspaceExit;
};

/// One episode as episodes.csv records it.
struct EpisodeRecord {
  std::string scenario;
  double time_limit_s = 0.0;
  std::uint64_t seed = 0;
  sim::Outcome outcome = sim::Outcome::kOngoing;
  double duration_s = 0.0;
  std::vector<std::string> uav_names;  // by UAV id
  std::vector<Removal> removals;       // in time order
  /// A red `+shield` spec's decisions behind its shield and the shield's
  /// overrides in the episode (-1, -1: red flies no shield).
  std::int64_t shield_decisions = -1, shield_overrides = -1;
};

using CauseCounts = std::array<int, sim::kRemovalCauseCount>;

/// One cell of the table.
struct EvalRow {
  std::string scenario;
  double time_limit_s = 0.0;
  int episodes = 0;
  int win = 0, standoff = 0, lose = 0;
  double mean_duration_s = 0.0;
  double mean_win_time_s = 0.0;          // over the won episodes (0 if none)
  double mean_lose_time_s = 0.0;         // over the lost episodes (0 if none)
  double red_survival = 0.0;             // fraction of episodes ending with every red UAV alive
  double mean_distance_m = 0.0;          // live red UAVs to their nearest live blue, over all decisions
  CauseCounts red_removals{};            // red UAVs removed, by cause, over every episode
  CauseCounts red_removals_in_losses{};  // the same over the lost episodes
  /// A red `+shield` spec: its decisions behind the shield and the overrides, over
  /// every episode of the cell (-1, -1: red flies no shield).
  std::int64_t shield_decisions = -1, shield_overrides = -1;
};

/// Throws UsageError for options Evaluate cannot fly (scenarios, time limits,
/// episodes, seed, jobs, and the red and blue specs, whose models it loads).
void CheckEvalOptions(const EvalOptions& options);

/// Plays every (scenario, time limit) cell; pure computation, no files. With
/// `episodes`, also returns every episode's record (cell by cell, seeds in order).
/// Under options.comm, every rank calls it and rank 0 gets the rows (the others: none).
std::vector<EvalRow> Evaluate(const EvalOptions& options, const config::Settings& settings,
                              std::vector<EpisodeRecord>* episodes = nullptr);

/// The rows as the winrates.json document and as a Markdown table.
std::string WinratesJson(const EvalOptions& options, const std::vector<EvalRow>& rows);
std::string WinratesMarkdown(const EvalOptions& options, const std::vector<EvalRow>& rows);
/// Every removal of every episode, one row each (an episode without removals: one
/// row with the removal columns empty): episodes.csv.
std::string EpisodesCsv(const std::vector<EpisodeRecord>& episodes);
/// Per cell: the red UAVs removed, by cause, in the lost episodes and in all of them.
std::string LossCausesMarkdown(const std::vector<EvalRow>& rows);

/// The tables of report.html (winrates and loss causes) as HTML.
std::string ReportHtmlBody(const EvalOptions& options, const std::vector<EvalRow>& rows);

/// Runs Evaluate and writes winrates.json, winrates.md and config.toml to options.out.
int Eval(const EvalOptions& options);

/// Declares `wingman eval` on `app` (it runs as an MPI job too).
Command DeclareEvalCommand(CLI::App& app, const CommandContext& context);

}  // namespace wingman::cli
