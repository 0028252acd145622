// What can happen to a UAV during an engagement, and how an engagement ends.
#pragma once

#include <span>
#include <string_view>

namespace wingman::sim {

enum class EventKind { kInterception, kCollision, kOutOfBounds };

/// One removal cause, at the substep it was judged.
struct Event {
  double t_s = 0.0;
  EventKind kind = EventKind::kInterception;
  int by = -1;      // interceptor (interception), other UAV (collision), -1 (out of bounds)
  int target = -1;  // the UAV removed
};

/// Why a UAV was removed, as the evaluation's records classify it.
enum class RemovalCause {
  kInterceptedByTarget,  // by the opponent it was assigned to (or flying against)
  kInterceptedByOther,   // by another opponent
  kCollisionTeammate,
  kCollisionOpponent,
  kAirspaceExit,
};
inline constexpr int kRemovalCauseCount = 5;

/// Outcome from red's side.
enum class Outcome { kOngoing, kWin, kStandoff, kLose };

/// What a decision period did to one UAV, for the rewards.
enum class Fate {
  kFlying,       // nothing: the dense shaping applies
  kIntercepted,  // an opponent intercepted it
  kScored,       // it intercepted an opponent
  kCrashed,      // collision or left the airspace
};

/// The fate of `uav` given the events of one decision period. Removal outranks scoring.
Fate FateOf(int uav, std::span<const Event> events);

std::string_view EventKindName(EventKind kind);
std::string_view OutcomeName(Outcome outcome);
/// intercepted_by_target, intercepted_by_other, collision_teammate, collision_opponent, airspace_exit.
std::string_view RemovalCauseName(RemovalCause cause);

}  // namespace wingman::sim
