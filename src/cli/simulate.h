// `wingman simulate`: fly one engagement and write its outputs.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/command.h"
#include "config/config.h"
#include "sim/policy.h"
#include "sim/scenario.h"

namespace wingman::cli {

struct SimulateOptions {
  std::string scenario = "2v2";
  std::string red = "matrix";
  std::string blue = "matrix";
  std::uint64_t seed = 7;
  double time_limit_s = 300.0;
  std::filesystem::path out = "out/simulate";
  bool force = false;                     // --force: move an earlier run's files aside (io::RunFolder)
  std::vector<std::string> command_line;  // the arguments after the program, for the run manifest
  std::filesystem::path config;           // empty: built-in defaults
  std::vector<std::string> overrides;     // --set section.key=value
};

/// Loads the settings a command runs with: defaults, then the file, then overrides.
config::Settings ResolveSettings(const std::filesystem::path& config_file, const std::vector<std::string>& overrides);

/// One recorded engagement: how it ended, and its data for the browser viewer.
struct RecordedEngagement {
  sim::Outcome outcome = sim::Outcome::kOngoing;
  std::string replay_json;  // io::ReplayDataJson
};

/// Flies one engagement with a recording and writes summary.json, trajectory.csv,
/// replay.acmi, replay.html and tracks.png (with each red UAV's real-time pursuit
/// reward) into `dir`.
RecordedEngagement RecordEngagement(const config::Settings& settings, const sim::Scenario& scenario, sim::Policy& red,
                                    sim::Policy& blue, std::uint64_t seed, double time_limit_s,
                                    const std::filesystem::path& dir, bool verbose);

/// Runs the engagement and writes summary.json, trajectory.csv, replay.acmi,
/// replay.html, tracks.png and config.toml into options.out. Returns the exit code.
int Simulate(const SimulateOptions& options);

/// Declares `wingman simulate` on `app`.
Command DeclareSimulateCommand(CLI::App& app, const CommandContext& context);

}  // namespace wingman::cli
