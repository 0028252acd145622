// The drag manoeuvre (beyond the paper; docs/MODEL.md §16): a UAV that an opponent
// is on flies away from every opponent's nose instead of towards a blue, so that
// the opponent that follows it exposes its tail to the UAV's teammates ("drag and
// bag": the dragger runs, the teammates shoot).
//
// Each own action is scored by the worst case, over every live opponent and every
// one of its actions, of that opponent's ThreatScore on the UAV at the end of one
// decision period (the larger, the safer); an action that leaves the airspace, or
// ends where the UAV can no longer pull out, scores lowest.
#pragma once

#include <span>

#include "sim/engagement.h"
#include "sim/matrix_game.h"

namespace wingman::sim {

class Evasion {
 public:
  /// The drag scores of UAV `id`'s actions now (computes the rollouts); sim::BestAction
  /// picks the action to fly from them.
  const Scores& Score(const Engagement& engagement, int id);

 private:
  ActionRollouts own_, opponent_;
  Scores scores_{};
};

}  // namespace wingman::sim
