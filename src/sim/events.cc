#include "sim/events.h"

namespace wingman::sim {

std::string_view EventKindName(EventKind kind) {
  switch (kind) {
    case EventKind::kInterception:
      return "interception";
    case EventKind::kCollision:
      return "collision";
    case EventKind::kOutOfBounds:
      return "out_of_bounds";
  }
  return "unknown";
}

std::string_view OutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kOngoing:
      return "ongoing";
    case Outcome::kWin:
      return "win";
    case Outcome::kStandoff:
      return "standoff";
    case Outcome::kLose:
      return "lose";
  }
  return "unknown";
}

std::string_view RemovalCauseName(RemovalCause cause) {
  switch (cause) {
    case RemovalCause::kInterceptedByTarget:
      return "intercepted_by_target";
    case RemovalCause::kInterceptedByOther:
      return "intercepted_by_other";
    case RemovalCause::kCollisionTeammate:
      return "collision_teammate";
    case RemovalCause::kCollisionOpponent:
      return "collision_opponent";
    case RemovalCause::kAirspaceExit:
      return "airspace_exit";
  }
  return "unknown";
}

Fate FateOf(int uav, std::span<const Event> events) {
  bool scored = false;
  for (const Event& e : events) {
    if (e.target == uav) return e.kind == EventKind::kInterception ? Fate::kIntercepted : Fate::kCrashed;
    if (e.by == uav && e.kind == EventKind::kInterception) scored = true;
  }
  return scored ? Fate::kScored : Fate::kFlying;
}

}  // namespace wingman::sim
