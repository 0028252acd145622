// `wingman ladder`: a cross-play round robin of policy specs, each pairing flown
// with each policy on both sides, rated by Bradley-Terry / Elo (ladder/ratings.h)
// with bootstrap intervals, anchored at the matrix game = 1000 (beyond the paper;
// docs/ladder.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/command.h"
#include "dist/communicator.h"

namespace CLI {
class App;
}

namespace wingman::cli {

/// One entry of the ladder: its name in the tables and the policy spec it flies.
struct LadderPolicy {
  std::string name;
  std::string spec;
};

struct LadderOptions {
  std::vector<std::string> policies;  // each --policy: SPEC or NAME=SPEC
  std::vector<std::string> scenarios = {"2v1", "2v2"};
  std::vector<double> time_limits_s = {60.0, 300.0};
  int episodes = 50;       // per pairing (red, blue) and cell
  std::uint64_t seed = 1;  // episode k of every pairing flies seed + k
  int bootstrap = 1000;    // resamples of the intervals
  int jobs = 0;
  std::filesystem::path out = "out/ladder";
  bool force = false;
  bool resume = false;
  std::filesystem::path config;
  std::vector<std::string> overrides;
  std::vector<std::string> command_line;
  dist::Communicator* comm = nullptr;  // as EvalOptions::comm
};

/// The --policy entries as names and specs. Throws UsageError for an empty list
/// or a single entry, an entry with an empty name or spec, a duplicate name, a
/// spec that does not parse, or a list without the anchor (a `matrix` entry).
std::vector<LadderPolicy> ParseLadderPolicies(const std::vector<std::string>& entries);

/// Declares `wingman ladder` on `app` (it runs as an MPI job too).
Command DeclareLadderCommand(CLI::App& app, const CommandContext& context);

/// Flies every ordered pairing not yet in DIR/pairings.json (all of them, unless
/// --resume), then writes ladder.json, ladder.md, heatmap.png and ladder.html.
int Ladder(const LadderOptions& options);

}  // namespace wingman::cli
