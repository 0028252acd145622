#include "sim/bracket.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/actions.h"
#include "test_support.h"

namespace wingman::sim {
namespace {

using testing::kPi;
using testing::Level;

TEST(Bracket, AngleIsHowFarRoundTheTargetTwoRedsAre) {
  const UavState target = Level(0, 0, 7000, 0);
  EXPECT_NEAR(BracketAngle(target, Level(0, -1000, 7000, 0), Level(0, 1000, 5000, 0)), kPi, 1e-12);
  EXPECT_NEAR(BracketAngle(target, Level(0, -1000, 7000, 0), Level(1000, 0, 7000, 0)), kPi / 2, 1e-12);
  EXPECT_NEAR(BracketAngle(target, Level(0, -1000, 7000, 0), Level(-1000, 0, 7000, 0)), kPi / 2, 1e-12);
  EXPECT_NEAR(BracketAngle(target, Level(0, -1000, 7000, 0), Level(0, -3000, 7000, 0)), 0.0, 1e-12);
}

TEST(Bracket, FliesRoundTheTargetToTheSideOppositeTheLeadOutsideItsReach) {
  Model m;
  const double reach = m.interception.range_m;
  m.interception.range_m = 1.0;  // no one intercepts: this test is about the path
  // blue2 flies north; red0 (the lead) 2 km behind it; red1 beside the lead, faster
  Engagement e(m, Scenario{2, 1}, 300.0,
               {Level(0, -2000, 7000, 0), Level(1500, -1800, 7000, 0, 250.0), Level(0, 0, 7000, 0)});
  Bracket bracket;
  const double radius = 1500.0;
  const double start = BracketAngle(e.uav(2).state, e.uav(0).state, e.uav(1).state);
  double closest = 1e9;
  std::vector<Controls> c(3, ActionControls(ActionIndex(Direction::kStraight, Throttle::kHold)));
  for (int k = 0; k < 40 && BracketAngle(e.uav(2).state, e.uav(0).state, e.uav(1).state) < 0.75 * kPi; ++k) {
    const Scores& s = bracket.Score(e, 1, 2, 0, radius);
    c[1] = ActionControls(BestAction(s));
    e.Step(c);
    const UavState &r = e.uav(1).state, &b = e.uav(2).state;
    closest = std::min(closest, std::hypot(r.x_m - b.x_m, r.y_m - b.y_m, r.z_m - b.z_m));
  }
  EXPECT_LT(start, kPi / 4);
  EXPECT_GE(BracketAngle(e.uav(2).state, e.uav(0).state, e.uav(1).state), 0.75 * kPi);
  EXPECT_GT(closest, reach);  // never within the blue's interception range
}

}  // namespace
}  // namespace wingman::sim
