#include "sim/evasion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/actions.h"
#include "test_support.h"

namespace wingman::sim {
namespace {

using testing::kPi;
using testing::Level;

Engagement Make(const Model& m, Scenario s, std::vector<UavState> starts) {
  return Engagement(m, s, 300.0, std::move(starts));
}

TEST(Evasion, AnActionThatLeavesTheAirspaceScoresLowestAndIsNeverFlown) {
  const Model m;
  // diving steeply just above the floor: the dives leave the airspace
  UavState low = Level(0, 0, m.airspace.altitude_min_m + 150.0, 0);
  low.gamma_rad = -0.5;
  const Engagement e = Make(m, {1, 1}, {low, Level(0, 3000, 7000, kPi)});
  Evasion evasion;
  const Scores& s = evasion.Score(e, 0);
  ASSERT_TRUE(std::any_of(s.begin(), s.end(), [](double x) { return std::isinf(x) && x < 0; }));
  const int chosen = BestAction(s);
  EXPECT_FALSE(std::isinf(s[chosen])) << ActionName(chosen);
}

TEST(Evasion, TurnsAwayFromANoseOnBlueRatherThanFlyingAtIt) {
  const Model m;
  // red flies south straight at a blue 2 km away whose nose is on it
  const Engagement e = Make(m, {1, 1}, {Level(0, 0, 7000, kPi), Level(0, -2000, 7000, 0)});
  Evasion evasion;
  const Scores s = evasion.Score(e, 0);
  const int chosen = BestAction(s);
  const int straight_on = ActionIndex(Direction::kStraight, Throttle::kAccelerate);
  EXPECT_GT(s[chosen], s[straight_on]);
  EXPECT_NE(chosen / 3, static_cast<int>(Direction::kStraight))
      << ActionName(chosen);  // action = 3 direction + throttle
}

TEST(Evasion, WorstCaseOverEveryOpponent) {
  const Model m;
  // the same red with a second blue far off: the near one's threat decides
  const Engagement one = Make(m, {1, 1}, {Level(0, 0, 7000, kPi), Level(0, -2000, 7000, 0)});
  const Engagement two =
      Make(m, {1, 2}, {Level(0, 0, 7000, kPi), Level(0, -2000, 7000, 0), Level(30000, 30000, 7000, 0)});
  Evasion a, b;
  EXPECT_EQ(a.Score(one, 0), b.Score(two, 0));
}

}  // namespace
}  // namespace wingman::sim
