#include "sim/evasion.h"

#include <algorithm>
#include <limits>

#include "sim/observation.h"

namespace wingman::sim {

const Scores& Evasion::Score(const Engagement& e, int id) {
  const Team team = e.uav(id).team;
  own_.Compute(e.uav(id).state, e.model());
  scores_.fill(std::numeric_limits<double>::infinity());
  for (int k = 0; k < e.uav_count(); ++k) {
    if (!e.uav(k).alive || e.uav(k).team == team) continue;
    opponent_.Compute(e.uav(k).state, e.model());
    for (int i = 0; i < kActionCount; ++i)
      for (int j = 0; j < kActionCount; ++j)
        scores_[i] = std::min(scores_[i], ThreatScore(Relate(opponent_.End(j), own_.End(i))));
  }
  for (int i = 0; i < kActionCount; ++i) {
    if (own_.LeavesAirspace(i))
      scores_[i] = -std::numeric_limits<double>::infinity();
    else if (scores_[i] == std::numeric_limits<double>::infinity())
      scores_[i] = 0.0;  // no opponent left
  }
  return scores_;
}

}  // namespace wingman::sim
