// The interface everything that flies implements, and the loop that flies it.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "sim/engagement.h"
#include "sim/reward.h"

namespace wingman::sim {

/// Decides the controls of one team's UAVs from the engagement state. A policy
/// may keep per-engagement state (a random stream, a held manoeuvre); Reset
/// starts it afresh. Implementations: scripted targets, the matrix game, and
/// (in wingman::rl) the learned networks.
/// How often a policy's safety shield overrode its choice (`+shield` specs).
struct ShieldTally {
  std::int64_t decisions = 0;  // UAV decisions made behind the shield
  std::int64_t overrides = 0;  // of which the shield flew another action than the policy's first choice
};

class Policy {
 public:
  virtual ~Policy() = default;
  /// A short name for logs and summaries, e.g. "matrix" or "straight".
  virtual std::string Name() const = 0;
  /// Called once before an engagement's first decision.
  virtual void Reset(const Engagement& engagement, Team team, std::uint64_t seed) {
    (void)engagement, (void)team, (void)seed;
  }
  /// Writes controls[id] for every live UAV `id` of `team`; leaves others alone.
  virtual void Decide(const Engagement& engagement, Team team, std::span<Controls> controls) = 0;
  /// The opponent UAV `id` was assigned at the last decision, or -1 when the
  /// policy has no assignments (plots then use the nearest opponent).
  virtual int AssignedTarget(int id) const {
    (void)id;
    return -1;
  }
  /// The role UAV `id` flew at the last decision, or none when the policy has no roles.
  virtual std::optional<Role> AssignedRole(int id) const {
    (void)id;
    return std::nullopt;
  }
  /// Behind a safety shield: its overrides since Reset; none for a policy without one.
  virtual std::optional<ShieldTally> ShieldCount() const { return std::nullopt; }
};

/// Called after every decision period, e.g. to record reward series.
using StepObserver = std::function<void(const Engagement&)>;

/// Flies `engagement` to its end: resets both policies with seeds derived from
/// `seed`, then alternates red decision, blue decision, Step.
Outcome RunEngagement(Engagement& engagement, Policy& red, Policy& blue, std::uint64_t seed,
                      const StepObserver& observer = {});

}  // namespace wingman::sim
