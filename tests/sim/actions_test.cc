#include "sim/actions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "sim/dynamics.h"
#include "test_support.h"

namespace wingman::sim {
namespace {

using testing::Deg;
using testing::Level;

UavState FlyAction(int a, double seconds) {
  const FlightParams f;
  UavState s = Level(0, 0, 7000, 0.0, 200.0);
  const HeldControls held = Hold(ActionControls(a));
  for (int k = 0; k < static_cast<int>(std::lround(seconds / f.substep_s)); ++k) Rk4Step(s, held, f.substep_s, f);
  return s;
}

TEST(Actions, FifteenDistinctNamedActions) {
  std::set<std::string> names;
  std::set<std::tuple<double, double, double>> controls;
  for (int a = 0; a < kActionCount; ++a) {
    names.insert(std::string(ActionName(a)));
    const Controls c = ActionControls(a);
    controls.insert({c.nx, c.nz, c.phi_rad});
  }
  EXPECT_EQ(names.size(), 15u);
  EXPECT_EQ(controls.size(), 15u);
  EXPECT_EQ(ActionName(ActionIndex(Direction::kLeft, Throttle::kAccelerate)), "left/accelerate");
}

TEST(Actions, EachDirectionMovesTheWayItsNameSays) {
  for (int t = 0; t < 3; ++t) {
    const auto throttle = static_cast<Throttle>(t);
    SCOPED_TRACE(t);
    const UavState straight = FlyAction(ActionIndex(Direction::kStraight, throttle), 3.0);
    EXPECT_NEAR(straight.z_m, 7000.0, 1e-6);
    EXPECT_NEAR(straight.psi_rad, 0.0, 1e-12);
    EXPECT_NEAR(straight.x_m, 0.0, 1e-9);

    const UavState climb = FlyAction(ActionIndex(Direction::kClimb, throttle), 3.0);
    EXPECT_GT(climb.z_m, 7000.0 + 100.0);
    EXPECT_GT(climb.gamma_rad, Deg(20));
    EXPECT_NEAR(climb.psi_rad, 0.0, 1e-12);

    const UavState dive = FlyAction(ActionIndex(Direction::kDive, throttle), 3.0);
    EXPECT_LT(dive.z_m, 7000.0 - 100.0);
    EXPECT_LT(dive.gamma_rad, -Deg(15));

    const UavState left = FlyAction(ActionIndex(Direction::kLeft, throttle), 3.0);
    EXPECT_LT(left.psi_rad, -Deg(30));  // heading is clockwise from north
    EXPECT_LT(left.x_m, -50.0);
    EXPECT_NEAR(left.z_m, 7000.0, 1e-6);  // a level turn

    const UavState right = FlyAction(ActionIndex(Direction::kRight, throttle), 3.0);
    EXPECT_GT(right.psi_rad, Deg(30));
    EXPECT_GT(right.x_m, 50.0);
    EXPECT_NEAR(right.z_m, 7000.0, 1e-6);
  }
}

TEST(Actions, ThrottleSettingsChangeSpeedAsNamed) {
  for (int d = 0; d < 5; ++d) {
    if (d == static_cast<int>(Direction::kClimb) || d == static_cast<int>(Direction::kDive)) continue;
    const auto direction = static_cast<Direction>(d);
    SCOPED_TRACE(d);
    EXPECT_LT(FlyAction(ActionIndex(direction, Throttle::kDecelerate), 2.0).v_mps, 190.0);
    EXPECT_NEAR(FlyAction(ActionIndex(direction, Throttle::kHold), 2.0).v_mps, 200.0, 1e-9);
    EXPECT_GT(FlyAction(ActionIndex(direction, Throttle::kAccelerate), 2.0).v_mps, 230.0);
  }
  // in a climb the throttle still orders the speeds
  const double slow = FlyAction(ActionIndex(Direction::kClimb, Throttle::kDecelerate), 2.0).v_mps;
  const double hold = FlyAction(ActionIndex(Direction::kClimb, Throttle::kHold), 2.0).v_mps;
  const double fast = FlyAction(ActionIndex(Direction::kClimb, Throttle::kAccelerate), 2.0).v_mps;
  EXPECT_LT(slow, hold);
  EXPECT_LT(hold, fast);
}

TEST(Actions, LevelTurnsBankAtAcosOfOneOverLoad) {
  const Controls right = ActionControls(ActionIndex(Direction::kRight, Throttle::kHold));
  EXPECT_DOUBLE_EQ(right.nz, 5.0);
  EXPECT_NEAR(std::cos(right.phi_rad), 0.2, 1e-12);
  const Controls left = ActionControls(ActionIndex(Direction::kLeft, Throttle::kHold));
  EXPECT_DOUBLE_EQ(left.phi_rad, -right.phi_rad);
}

}  // namespace
}  // namespace wingman::sim
