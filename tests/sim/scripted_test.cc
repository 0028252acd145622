#include "sim/scripted.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "sim/actions.h"
#include "test_support.h"

namespace wingman::sim {
namespace {

using testing::Level;

// A red target flown by `policy` far from a blue that just flies straight.
Engagement Lone(const Model& m, double limit) {
  return Engagement(m, Scenario{1, 1}, limit,
                    std::vector<UavState>{Level(0, 0, 7000, 0.3), Level(0, -40000, 7000, 0.0)});
}

TEST(ScriptedTargets, StraightHoldsItsLine) {
  const Model m;
  Engagement e = Lone(m, 100.0);
  StraightPolicy red, blue;
  RunEngagement(e, red, blue, 1);
  const UavState s = e.uav(0).state;
  EXPECT_NEAR(s.z_m, 7000.0, 1e-6);
  EXPECT_NEAR(s.v_mps, 200.0, 1e-9);
  EXPECT_NEAR(s.psi_rad, 0.3, 1e-12);
  EXPECT_NEAR(std::hypot(s.x_m, s.y_m), 20000.0, 1e-6);
}

TEST(ScriptedTargets, CircleFliesALevelTurnOfItsDrawnRadius) {
  const Model m;
  std::set<int> sides;
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    Engagement e = Lone(m, 120.0);
    CirclePolicy red;
    StraightPolicy blue;
    red.Reset(e, Team::kRed, seed);
    const double r = red.signed_radii_m()[0];
    ASSERT_GE(std::abs(r), m.scripted.circle_radius_min_m);
    ASSERT_LE(std::abs(r), m.scripted.circle_radius_max_m);
    sides.insert(r > 0 ? 1 : -1);
    // the centre is one radius to the turning side of the start
    const double cx = r * std::cos(0.3), cy = -r * std::sin(0.3);
    std::vector<Controls> c(2);
    double worst = 0.0;
    for (int k = 0; k < 120; ++k) {
      red.Decide(e, Team::kRed, c);
      blue.Decide(e, Team::kBlue, c);
      e.Step(c);
      const UavState& s = e.uav(0).state;
      worst = std::max(worst, std::abs(std::hypot(s.x_m - cx, s.y_m - cy) - std::abs(r)));
      ASSERT_NEAR(s.z_m, 7000.0, 1e-6);
    }
    EXPECT_LT(worst, 1e-3 * std::abs(r)) << "seed " << seed;
  }
  EXPECT_EQ(sides.size(), 2u);  // both sides get drawn
}

TEST(ScriptedTargets, RandomRedrawsEveryHoldAndIsSeeded) {
  Model m;  // an airspace so tall that the envelope protection never acts
  m.airspace.altitude_min_m = -100000.0;
  m.airspace.altitude_max_m = 100000.0;
  auto controls_sequence = [&](std::uint64_t seed) {
    Engagement e = Lone(m, 60.0);
    RandomPolicy red;
    StraightPolicy blue;
    red.Reset(e, Team::kRed, seed);
    std::vector<Controls> c(2);
    std::vector<double> phis;
    while (!e.done()) {
      red.Decide(e, Team::kRed, c);
      blue.Decide(e, Team::kBlue, c);
      phis.push_back(c[0].phi_rad * 10 + c[0].nz + c[0].nx * 100);
      e.Step(c);
    }
    return phis;
  };
  const auto a = controls_sequence(4), b = controls_sequence(4), c = controls_sequence(5);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // constant within each 5 s hold, and more than one manoeuvre overall
  std::set<double> distinct;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (k % 5 != 0) {
      ASSERT_EQ(a[k], a[k - 1]) << k;
    }
    distinct.insert(a[k]);
  }
  EXPECT_GT(distinct.size(), 3u);
}

TEST(ScriptedTargets, RandomNeverFliesOutOfTheAirspace) {
  const Model m;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    Engagement e(m, Scenario{1, 1}, 300.0, std::vector<UavState>{Level(0, 0, 7000, 0.0), Level(0, -90000, 7000, 0.0)});
    RandomPolicy red;
    StraightPolicy blue;
    RunEngagement(e, red, blue, seed);
    EXPECT_TRUE(e.events().empty()) << "seed " << seed;
    EXPECT_EQ(e.outcome(), Outcome::kStandoff);
  }
}

TEST(ScriptedTargets, RandomDrawsNoDiveNearTheFloor) {
  const Model m;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    Engagement e(m, Scenario{1, 1}, 60.0, std::vector<UavState>{Level(0, 0, 2500, 0.0), Level(0, -40000, 7000, 0.0)});
    RandomPolicy red;
    red.Reset(e, Team::kRed, seed);
    std::vector<Controls> c(2);
    red.Decide(e, Team::kRed, c);
    EXPECT_GE(c[0].nz, 0.0) << "seed " << seed;  // dives pull negative g
  }
}

}  // namespace
}  // namespace wingman::sim
