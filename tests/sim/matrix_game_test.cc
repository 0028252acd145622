#include "sim/matrix_game.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim/dynamics.h"
#include "sim/reward.h"
#include "sim/rng.h"
#include "sim/scripted.h"
#include "test_support.h"

namespace wingman::sim {
namespace {

using testing::Deg;
using testing::kPi;
using testing::Level;

// The b x r reference: every (i, j) pair simulated jointly from scratch, with
// the interception rule judged at each substep and the pursuit shaping at the end.
PayoffMatrix BruteForceMatrix(const UavState& own0, const UavState& opp0, const Model& m) {
  const InterceptionTest intercepts(m.interception);
  const int n = SubstepsPerDecision(m.flight);
  const double dt = m.flight.decision_period_s / n;
  const MatrixGameParams& p = m.matrix_game;
  PayoffMatrix g;
  for (int i = 0; i < kActionCount; ++i) {
    for (int j = 0; j < kActionCount; ++j) {
      UavState own = own0, opp = opp0;
      const HeldControls hi = Hold(ActionControls(i)), hj = Hold(ActionControls(j));
      double value = std::numeric_limits<double>::quiet_NaN();
      bool leaves = false;
      const double collision_sq = m.airspace.collision_distance_m * m.airspace.collision_distance_m;
      for (int k = 0; k < n; ++k) {
        const Vec3 own_before = Position(own), opp_before = Position(opp);
        Rk4Step(own, hi, dt, m.flight);
        Rk4Step(opp, hj, dt, m.flight);
        leaves = leaves || own.z_m <= m.airspace.altitude_min_m || own.z_m >= m.airspace.altitude_max_m;
        if (std::isnan(value) && !p.plain &&
            ClosestApproachSq(own_before, Position(own), opp_before, Position(opp)) < collision_sq)
          value = p.collision_payoff;
        const bool judged = k + 1 == n || !m.interception.at_decisions_only;
        if (std::isnan(value) && judged && intercepts(own, opp)) value = p.interception_payoff;
        if (std::isnan(value) && judged && intercepts(opp, own)) value = -p.interception_payoff;
      }
      // straight-line collision look-ahead past the period, sampled finely
      for (int k = 1; std::isnan(value) && !p.plain && k <= 3000; ++k) {
        const double t = p.collision_horizon_s * k / 3000.0;
        const Vec3 a = Position(own), b = Position(opp), va = Velocity(own), vb = Velocity(opp);
        const double dx = b.x + t * vb.x - a.x - t * va.x, dy = b.y + t * vb.y - a.y - t * va.y,
                     dz = b.z + t * vb.z - a.z - t * va.z;
        if (dx * dx + dy * dy + dz * dz < collision_sq) value = p.collision_payoff;
      }
      // can it still level off before the floor or ceiling at the recovery load?
      const double radius = own.v_mps * own.v_mps / (m.flight.gravity_mps2 * (p.recovery_load - 1.0));
      const double lowest = own.z_m - radius * (1.0 - std::cos(own.gamma_rad));
      const double highest = own.z_m + radius * (1.0 - std::cos(own.gamma_rad));
      if (!p.plain && ((own.gamma_rad < 0 && lowest <= m.airspace.altitude_min_m) ||
                       (own.gamma_rad >= 0 && highest >= m.airspace.altitude_max_m)))
        leaves = true;
      if (leaves) value = p.out_of_bounds_payoff;
      if (std::isnan(value)) {
        const PursuitTerms t = PursuitShapingTerms(own, opp, p.d_opt_m, p.d0_m, m.flight.speed_max_mps);
        value = p.w_angle * t.angle + p.w_distance * t.distance + p.w_velocity * t.velocity;
      }
      g[i][j] = value;
    }
  }
  return g;
}

UavState RandomState(Rng& rng, double spread_m) {
  UavState s;
  s.x_m = rng.Uniform(-spread_m, spread_m);
  s.y_m = rng.Uniform(-spread_m, spread_m);
  s.z_m = rng.Uniform(1200, 12800);
  s.v_mps = rng.Uniform(100, 300);
  s.gamma_rad = rng.Uniform(-Deg(60), Deg(60));
  s.psi_rad = rng.Uniform(-kPi, kPi);
  return s;
}

// Our game, the plain one-step game and interceptions judged at decisions only.
class MatrixGameVariants : public ::testing::TestWithParam<int> {};

TEST_P(MatrixGameVariants, PayoffsMatchTheBruteForceReferenceOnRandomStates) {
  Model model;
  model.matrix_game.plain = GetParam() == 1;
  model.interception.at_decisions_only = GetParam() == 2;
  model.matrix_game.collision_payoff = -3.0;  // tell the terminal values apart
  model.matrix_game.out_of_bounds_payoff = -2.5;
  const MatrixGame game(model);
  Rng rng(2024);
  int terminal_entries = 0, collisions = 0;
  for (int trial = 0; trial < 60; ++trial) {
    // close pairs exercise the predicted interceptions, far ones the shaping
    const double spread = trial % 2 == 0 ? 700.0 : 8000.0;
    const UavState own = RandomState(rng, spread);
    UavState opp = RandomState(rng, spread);
    if (trial % 5 == 1) {  // head-on, 400 m apart: the collision look-ahead
      opp = own;
      opp.y_m += 400.0 * std::cos(own.psi_rad) * std::cos(own.gamma_rad);
      opp.x_m += 400.0 * std::sin(own.psi_rad) * std::cos(own.gamma_rad);
      opp.z_m += 400.0 * std::sin(own.gamma_rad);
      opp.psi_rad = WrapPi(own.psi_rad + kPi);
      opp.gamma_rad = -own.gamma_rad;
    }
    if (trial % 3 == 0) {  // a tail chase in range, either way round
      opp = own;
      opp.y_m += 400.0 * std::cos(own.psi_rad);
      opp.x_m += 400.0 * std::sin(own.psi_rad);
      opp.z_m += 400.0 * std::sin(own.gamma_rad);
    }
    ActionRollouts a, b;
    a.Compute(own, model);
    b.Compute(opp, model);
    const PayoffMatrix fast = game.Matrix(a, b);
    const PayoffMatrix slow = BruteForceMatrix(own, opp, model);
    for (int i = 0; i < kActionCount; ++i) {
      for (int j = 0; j < kActionCount; ++j) {
        ASSERT_NEAR(fast[i][j], slow[i][j], 1e-9) << "trial " << trial << " i " << i << " j " << j;
        terminal_entries += std::abs(std::abs(slow[i][j]) - 2.0) < 1e-12 ? 1 : 0;
        collisions += slow[i][j] == -3.0 ? 1 : 0;
      }
    }
  }
  EXPECT_GT(terminal_entries, 100);  // the interception branches were exercised
  if (model.matrix_game.plain) {
    EXPECT_EQ(collisions, 0);  // the plain game predicts none
  } else {
    EXPECT_GT(collisions, 20);  // and the collision ones
  }
}

INSTANTIATE_TEST_SUITE_P(Switches, MatrixGameVariants, ::testing::Values(0, 1, 2));

TEST(MatrixGame, ScoresAreSummedRowMinimaAgainstTheReference) {
  const Model model;
  const MatrixGame game(model);
  Rng rng(99);
  for (int trial = 0; trial < 20; ++trial) {
    const int reds = 1 + trial % 3;
    const UavState blue = RandomState(rng, 3000.0);
    ActionRollouts own;
    own.Compute(blue, model);
    std::vector<ActionRollouts> opp(reds);
    std::vector<const ActionRollouts*> ptrs;
    Scores expected{};
    for (int k = 0; k < reds; ++k) {
      const UavState red = RandomState(rng, 3000.0);
      opp[k].Compute(red, model);
      ptrs.push_back(&opp[k]);
      const PayoffMatrix g = BruteForceMatrix(blue, red, model);
      for (int i = 0; i < kActionCount; ++i) {
        double row_min = g[i][0];
        for (int j = 1; j < kActionCount; ++j) row_min = std::min(row_min, g[i][j]);
        expected[i] += row_min;
      }
    }
    const Scores scores = game.Score(own, ptrs);
    for (int i = 0; i < kActionCount; ++i) ASSERT_NEAR(scores[i], expected[i], 1e-9);
    // the argmax agrees unless two rows are within rounding of each other
    int ref = 0;
    for (int i = 1; i < kActionCount; ++i)
      if (expected[i] > expected[ref] + 1e-9) ref = i;
    EXPECT_EQ(BestAction(scores), ref);
  }
}

TEST(MatrixGame, InlineShapingEqualsThePursuitReward) {
  const Model model;
  const MatrixGame game(model);
  ActionRollouts a, b;
  a.Compute(Level(0, 0, 7000, 0.3), model);
  b.Compute(Level(4000, 6000, 8000, -2.0, 250), model);
  for (int i = 0; i < kActionCount; ++i)
    for (int j = 0; j < kActionCount; ++j)
      ASSERT_NEAR(game.Payoff(a, i, b, j), game.Shaping(a.End(i), b.End(j)), 1e-12);
}

TEST(MatrixGame, TiesGoToTheLowestAction) {
  Scores flat{};
  EXPECT_EQ(BestAction(flat), 0);
  flat[4] = 1.0;
  flat[9] = 1.0;
  EXPECT_EQ(BestAction(flat), 4);
}

TEST(MatrixGame, BlueBehindARedClosesInAndIntercepts) {
  const Model model;
  // red 2 km ahead of blue, both heading north; red flies straight
  Engagement e(model, Scenario{1, 1}, 120.0, std::vector<UavState>{Level(0, 2000, 7000, 0.0), Level(0, 0, 7000, 0.0)});
  MatrixGamePolicy blue;
  StraightPolicy red;
  const int first = blue.ChooseAction(e, 1);
  EXPECT_EQ(first / 3, static_cast<int>(Direction::kStraight)) << ActionName(first);
  EXPECT_EQ(first % 3, static_cast<int>(Throttle::kAccelerate)) << ActionName(first);
  RunEngagement(e, red, blue, 1);
  EXPECT_EQ(e.outcome(), Outcome::kLose);
  ASSERT_EQ(e.events().size(), 1u);
  EXPECT_EQ(e.events()[0].kind, EventKind::kInterception);
  EXPECT_EQ(e.events()[0].by, 1);
  EXPECT_LT(e.events()[0].t_s, 30.0);
}

TEST(MatrixGame, TurnsTowardsARedOffItsWing) {
  const Model model;
  for (double side : {+1.0, -1.0}) {
    // red 5 km abeam of blue's nose, flying away from blue: blue turns towards it
    Engagement e(model, Scenario{1, 1}, 60.0,
                 std::vector<UavState>{Level(side * 5000, 0, 7000, side * kPi / 2), Level(0, 0, 7000, 0.0)});
    MatrixGamePolicy blue;
    const int a = blue.ChooseAction(e, 1);
    EXPECT_EQ(a / 3, static_cast<int>(side > 0 ? Direction::kRight : Direction::kLeft)) << ActionName(a);
  }
}

TEST(MatrixGame, AvoidsFlyingOutOfTheAirspace) {
  const Model model;
  // just above the floor, the red straight below: diving would pay in shaping
  UavState blue = Level(0, 0, 1025, 0.0);
  blue.gamma_rad = -Deg(5);
  Engagement e(model, Scenario{1, 1}, 60.0, std::vector<UavState>{Level(0, 3000, 1200, 0.0), blue});
  MatrixGamePolicy policy;
  const int a = policy.ChooseAction(e, 1);
  EXPECT_NE(a / 3, static_cast<int>(Direction::kDive)) << ActionName(a);
  EXPECT_DOUBLE_EQ(policy.last_scores()[ActionIndex(Direction::kDive, Throttle::kHold)], -2.0);
}

TEST(MatrixGame, NoOpponentsFliesStraight) {
  const Model model;
  Engagement e(model, Scenario{1, 1}, 60.0, std::vector<UavState>{Level(0, 700, 7000, 0.0), Level(0, 0, 7000, 0.0)});
  StraightPolicy red, blue;
  e.Step(std::vector<Controls>{{0, 1, 0}, {0, 1, 0}});  // blue intercepts red in the first substep
  ASSERT_FALSE(e.uav(0).alive);
  MatrixGamePolicy policy;
  EXPECT_EQ(policy.ChooseAction(e, 1), ActionIndex(Direction::kStraight, Throttle::kHold));
}

}  // namespace
}  // namespace wingman::sim
