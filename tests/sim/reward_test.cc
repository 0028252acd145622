#include "sim/reward.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_support.h"

namespace wingman::sim {
namespace {

using testing::kPi;
using testing::Level;

const PursuitRewardParams kPursuit;
const BaitRewardParams kBait;
constexpr double kVmax = 300.0;

TEST(PursuitReward, TailChaseAtTheOptimalDistance) {
  // alpha_U = alpha_T = 0: r_p = 1; d = d_opt: r_d = 1; r_v = 200/300
  const UavState u = Level(0, 0, 7000, 0.0);
  const UavState t = Level(0, 800, 7000, 0.0);
  const PursuitTerms terms = PursuitShapingTerms(u, t, 800.0, 2000.0, kVmax);
  EXPECT_NEAR(terms.angle, 1.0, 1e-12);
  EXPECT_NEAR(terms.distance, 1.0, 1e-12);
  EXPECT_NEAR(terms.velocity, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(PursuitShaping(u, t, kPursuit, kVmax), 0.4 + 0.3 + 0.3 * 2.0 / 3.0, 1e-12);
}

TEST(PursuitReward, HeadOnAtTwoAndAHalfD0) {
  // head-on: alpha_U = 0, alpha_T = pi: r_p = 1/2; d - d_opt = 2000 = d0: r_d = e^-1
  const UavState u = Level(0, 0, 7000, 0.0);
  const UavState t = Level(0, 2800, 7000, kPi);
  EXPECT_NEAR(PursuitShaping(u, t, kPursuit, kVmax), 0.4 * 0.5 + 0.3 * std::exp(-1.0) + 0.3 * 2.0 / 3.0, 1e-12);
}

TEST(PursuitReward, TargetOnTheTail) {
  // the target is behind, chasing: alpha_U = pi, alpha_T = pi; U flies away: r_v = -200/300
  const UavState u = Level(0, 0, 7000, 0.0);
  const UavState t = Level(0, -800, 7000, 0.0);
  EXPECT_NEAR(PursuitShaping(u, t, kPursuit, kVmax), 0.4 * 0.0 + 0.3 * 1.0 - 0.3 * 2.0 / 3.0, 1e-12);
}

TEST(PursuitReward, BeamGeometry) {
  // target 1 km east flying north: alpha_U = 90 deg, alpha_T = 90 deg, r_v = 0
  const UavState u = Level(0, 0, 7000, 0.0);
  const UavState t = Level(1000, 0, 7000, 0.0);
  EXPECT_NEAR(PursuitShaping(u, t, kPursuit, kVmax), 0.4 * 0.5 + 0.3 * std::exp(-0.1), 1e-12);
}

TEST(PursuitReward, TerminalValuesReplaceTheShaping) {
  const UavState u = Level(0, 0, 7000, 0.0);
  const UavState t = Level(0, 800, 7000, 0.0);
  EXPECT_EQ(PursuitReward(u, t, Fate::kScored, kPursuit, kVmax), kPursuit.r_intercept);
  EXPECT_EQ(PursuitReward(u, t, Fate::kIntercepted, kPursuit, kVmax), kPursuit.r_intercepted);
  EXPECT_EQ(PursuitReward(u, t, Fate::kCrashed, kPursuit, kVmax), kPursuit.r_punish);
  // intercepting outweighs trailing at the best dense reward forever (gamma 0.95)
  EXPECT_GT(kPursuit.r_intercept, PursuitShaping(u, t, kPursuit, kVmax) / (1.0 - 0.95));
  EXPECT_EQ(PursuitReward(u, t, Fate::kFlying, kPursuit, kVmax), PursuitShaping(u, t, kPursuit, kVmax));
}

TEST(TeammateCrowdingCost, FallsLinearlyToZeroAtTheClearanceAndIsOffByDefault) {
  PursuitRewardParams p;
  EXPECT_EQ(TeammateCrowdingCost(0.0, p), 0.0);  // the paper: no clearance
  p.teammate_clearance_m = 500.0;
  p.teammate_penalty = 2.0;
  EXPECT_NEAR(TeammateCrowdingCost(0.0, p), 2.0, 1e-12);
  EXPECT_NEAR(TeammateCrowdingCost(125.0, p), 1.5, 1e-12);
  EXPECT_EQ(TeammateCrowdingCost(500.0, p), 0.0);
  EXPECT_EQ(TeammateCrowdingCost(3000.0, p), 0.0);
  EXPECT_EQ(TeammateCrowdingCost(std::numeric_limits<double>::infinity(), p), 0.0);  // no teammate
}

TEST(BaitReward, AheadOfAChasingTargetAtTheOptimalDistance) {
  // the target 1500 m behind, flying at the bait: alpha_T = pi = alpha_opt, d = d_opt
  const UavState u = Level(0, 0, 7000, 0.0);
  const UavState t = Level(0, -1500, 7000, 0.0);
  const BaitTerms terms = BaitShapingTerms(u, t, kBait, 800.0);
  EXPECT_NEAR(terms.angle, 1.0, 1e-12);
  EXPECT_NEAR(terms.distance, 1.0, 1e-12);
  EXPECT_NEAR(BaitReward(u, t, Fate::kFlying, kBait, 800.0), 1.0, 1e-12);
}

TEST(BaitReward, TargetTurnedAwayScoresLow) {
  // the target flies away from the bait: alpha_T = 0, |0 - pi| / (pi/6) = 6
  const UavState u = Level(0, 0, 7000, 0.0);
  const UavState t = Level(0, -3500, 7000, kPi);
  const BaitTerms terms = BaitShapingTerms(u, t, kBait, 800.0);
  EXPECT_NEAR(terms.angle, 2.0 * std::exp(-6.0) - 1.0, 1e-12);
  EXPECT_NEAR(terms.distance, std::exp(-1.0), 1e-12);
  EXPECT_NEAR(BaitReward(u, t, Fate::kFlying, kBait, 800.0), 0.5 * terms.angle + 0.5 * terms.distance, 1e-12);
}

TEST(BaitReward, TheConePenaltyAppliesOnlyInsideTheTargetsZone) {
  BaitRewardParams p = kBait;
  p.cone_penalty = 0.7;
  const UavState u = Level(0, 0, 7000, 0.0);
  // 600 m ahead of a chasing target: inside its 800 m zone, tail towards it
  const UavState close = Level(0, -600, 7000, 0.0);
  EXPECT_TRUE(BaitShapingTerms(u, close, p, 800.0).in_cone);
  EXPECT_NEAR(BaitReward(u, close, Fate::kFlying, p, 800.0), BaitReward(u, close, Fate::kFlying, kBait, 800.0) - 0.7,
              1e-12);
  // at d_opt, or nose on to the target at 600 m: outside the zone, no penalty
  const UavState far = Level(0, -1500, 7000, 0.0);
  const UavState ahead = Level(0, 600, 7000, kPi);
  EXPECT_FALSE(BaitShapingTerms(u, far, p, 800.0).in_cone);
  EXPECT_FALSE(BaitShapingTerms(u, ahead, p, 800.0).in_cone);
  EXPECT_EQ(BaitReward(u, ahead, Fate::kFlying, p, 800.0), BaitReward(u, ahead, Fate::kFlying, kBait, 800.0));
}

TEST(BaitReward, TerminalValues) {
  const UavState u = Level(0, 0, 7000, 0.0);
  const UavState t = Level(0, -1500, 7000, 0.0);
  EXPECT_EQ(BaitReward(u, t, Fate::kIntercepted, kBait, 800.0), kBait.r_intercepted);
  EXPECT_EQ(BaitReward(u, t, Fate::kCrashed, kBait, 800.0), kBait.r_punish);
  // the paper's bait has no r_final for scoring: it keeps its shaping
  EXPECT_EQ(BaitReward(u, t, Fate::kScored, kBait, 800.0), BaitReward(u, t, Fate::kFlying, kBait, 800.0));
}

}  // namespace
}  // namespace wingman::sim
