// An engagement recorded into memory for the writers in src/io (the core does no I/O).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/events.h"
#include "sim/reward.h"
#include "sim/types.h"

namespace wingman::sim {

struct RecordedUav {
  std::string name;  // "red0", "blue1", ...
  Team team = Team::kRed;
};

/// The world at one instant. Substep frames come every integration step;
/// decision frames (decision == true) at every decision, with the controls
/// that will be held until the next one. A removed UAV keeps its last state.
struct Frame {
  double t_s = 0.0;
  bool decision = false;
  std::vector<UavState> states;
  std::vector<Controls> controls;
  std::vector<std::uint8_t> alive;
};

/// What the policies had decided at one decision instant, by UAV id: the
/// opponent each UAV was assigned (-1: none) and its role (none: the policy has no roles).
struct DecisionLabels {
  double t_s = 0.0;
  std::vector<int> target;
  std::vector<std::optional<Role>> role;
};

struct Recording {
  std::string scenario;  // "2v2"
  std::uint64_t seed = 0;
  double time_limit_s = 0.0;
  std::vector<RecordedUav> uavs;  // indexed by UAV id
  std::vector<Frame> frames;      // in time order
  std::vector<Event> events;      // in time order
  Outcome outcome = Outcome::kOngoing;
  double duration_s = 0.0;
  // Optional per-decision series (e.g. each red UAV's pursuit reward) for plots:
  // series_names[k] names series_values[f][k] at decision frame f.
  std::vector<std::string> series_names;
  std::vector<std::vector<double>> series_values;
  // Optional: the policies' assignments at every decision instant, in time order.
  std::vector<DecisionLabels> labels;
};

}  // namespace wingman::sim
