// The bracket manoeuvre (beyond the paper; docs/MODEL.md §16): while a teammate (the
// lead) pursues a blue, a second red flies round that blue, outside its reach, to
// the side opposite the lead, so that whichever red the blue turns on, it shows its
// tail to the other.
//
// The red steers for a point on the horizontal circle of radius `radius_m` round
// the target (where it will be at the period's end, flying on as now), at its
// altitude, at most 30 degrees further round (the shorter way) towards the bearing
// opposite the lead's, so that the chord stays near the circle; each own action is
// scored by minus the distance from its end-of-period position to that point, and
// an action that leaves the airspace (or can no longer pull out) scores lowest.
#pragma once

#include "sim/engagement.h"
#include "sim/matrix_game.h"

namespace wingman::sim {

/// How far round the target two reds are (the horizontal angle at `target` between
/// them), radians in [0, pi].
double BracketAngle(const UavState& target, const UavState& lead, const UavState& red);

class Bracket {
 public:
  /// The bracket scores of UAV `id`'s actions round `target` against `lead` (with no
  /// lead, -1, it steers for the nearest point of the circle).
  const Scores& Score(const Engagement& engagement, int id, int target, int lead, double radius_m);

 private:
  ActionRollouts own_;
  Scores scores_{};
};

}  // namespace wingman::sim
