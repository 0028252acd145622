// The training shield's contract, checked on any TrainingEnv over `steps`
// decisions of one learner proposing `proposed` (with Q-values `q`, may be empty).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <span>
#include <vector>

#include "rl/training_env.h"
#include "sim/shield.h"

namespace wingman::rl::testing {

/// Expects every transition to hold an action with the fewest threats (the
/// independent shield `judge` sees), the proposal whenever it is safe, and, when
/// `q` is given and the proposal is threatened, the safe action `q` ranks highest.
/// Returns how many decisions the shield overrode.
inline int CheckShieldedSteps(TrainingEnv& env, const std::function<const sim::Engagement&()>& engagement,
                              const std::function<int()>& learner, int proposed, std::span<const float> q, int steps) {
  sim::SafetyShield judge;
  int overridden = 0;
  std::vector<Transition> t;
  const std::vector<int> actions = {proposed};
  for (int step = 0; step < steps; ++step) {
    const sim::Engagement& e = engagement();
    judge.Prepare(e);
    const sim::ThreatCounts threats = judge.Threats(e, learner());
    const int fewest = *std::min_element(threats.begin(), threats.end());
    t.clear();
    env.Step(Proposals{actions, {}, {}, q, {}, {}}, t);
    EXPECT_EQ(t.size(), 1u);
    if (t.size() != 1) return overridden;
    const int flown = t[0].action;
    EXPECT_EQ(threats[flown], fewest) << "step " << step;
    if (fewest == 0 && threats[proposed] == 0) {
      EXPECT_EQ(flown, proposed) << "step " << step;
    }
    if (!q.empty() && fewest == 0 && threats[proposed] > 0) {
      int best = -1;
      for (int a = 0; a < sim::kActionCount; ++a)
        if (threats[a] == 0 && (best < 0 || q[a] > q[best])) best = a;
      EXPECT_EQ(flown, best) << "step " << step;
    }
    overridden += flown != proposed ? 1 : 0;
  }
  return overridden;
}

}  // namespace wingman::rl::testing
