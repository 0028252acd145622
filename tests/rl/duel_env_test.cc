#include "rl/duel_env.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "rl/network_policy.h"
#include "shield_checks.h"
#include "sim/actions.h"
#include "sim/reward.h"

namespace wingman::rl {
namespace {

TEST(DuelEnv, RewardIsThePursuitShapingWhileFlying) {
  const sim::Model m;
  DuelEnv env(m, Role::kPursuit, Opponent::kStraight, 300.0, 3);
  sim::Observation next{};
  const sim::Engagement& e = env.engagement();
  const DuelEnv::StepResult r = env.Act(sim::ActionIndex(sim::Direction::kStraight, sim::Throttle::kHold), next);
  EXPECT_FALSE(r.done);
  EXPECT_NEAR(r.reward, sim::PursuitShaping(e.uav(0).state, e.uav(1).state, m.pursuit, 300.0), 1e-6);
  EXPECT_EQ(next, sim::Observe(e.uav(0).state, e.uav(1).state, m));
  EXPECT_EQ(env.observation(), next);
}

TEST(StepReward, APursuerNearALiveTeammatePaysTheCrowdingCostWhileFlying) {
  sim::Model m;
  m.pursuit.teammate_clearance_m = 500.0;
  // reds 0 and 1 side by side 200 m apart, red 2 far behind, blue far ahead
  const std::vector<sim::UavState> starts = {
      {0, 0, 7000, 200, 0, 0}, {200, 0, 7000, 200, 0, 0}, {5000, -8000, 7000, 200, 0, 0}, {0, 9000, 7000, 200, 0, 0}};
  sim::Engagement e(m, sim::Scenario{3, 1}, 300.0, starts);
  const std::vector<sim::Controls> level(4, sim::ActionControls(0));
  e.Step(level);
  ASSERT_EQ(sim::FateOf(0, e.LastStepEvents()), sim::Fate::kFlying);
  const auto shaping = [&](int uav) {
    return sim::PursuitReward(e.uav(uav).state, e.uav(3).state, sim::Fate::kFlying, m.pursuit, m.flight.speed_max_mps);
  };
  const double gap = std::hypot(e.uav(1).state.x_m - e.uav(0).state.x_m, e.uav(1).state.y_m - e.uav(0).state.y_m,
                                e.uav(1).state.z_m - e.uav(0).state.z_m);
  EXPECT_NEAR(StepReward(Role::kPursuit, e, 0, 3), shaping(0) - (1.0 - gap / 500.0), 1e-5);
  EXPECT_NEAR(StepReward(Role::kPursuit, e, 2, 3), shaping(2), 1e-5);  // beyond the clearance
  // the bait's reward is the paper's whatever the clearance
  EXPECT_NEAR(StepReward(Role::kBait, e, 0, 3),
              sim::BaitReward(e.uav(0).state, e.uav(3).state, sim::Fate::kFlying, m.bait, m.interception.range_m),
              1e-5);
}

TEST(StepReward, WithAHorizonTheCrowdingCostReadsTheClosestApproachFlyingStraight) {
  sim::Model m;
  m.pursuit.teammate_clearance_m = 500.0;
  m.pursuit.teammate_penalty = 2.0;
  // reds 0 and 1 head on, 2 km apart, both at 200 m/s; the blue far to the east
  const std::vector<sim::UavState> starts = {
      {0, 0, 7000, 200, 0, 0}, {0, 2000, 7000, 200, 0, M_PI}, {20000, 1000, 7000, 200, 0, 0}};
  sim::Engagement e(m, sim::Scenario{2, 1}, 300.0, starts);
  e.Step(std::vector<sim::Controls>(3, sim::ActionControls(0)));
  const double shaping =
      sim::PursuitReward(e.uav(0).state, e.uav(2).state, sim::Fate::kFlying, m.pursuit, m.flight.speed_max_mps);
  EXPECT_NEAR(StepReward(Role::kPursuit, e, 0, 2), shaping, 1e-5);  // 1.6 km apart now
  m.pursuit.teammate_horizon_s = 5.0;                               // they meet within 5 s
  EXPECT_NEAR(StepReward(Role::kPursuit, e, 0, 2), shaping - 2.0, 1e-4);
}

TEST(DuelEnv, AnExtendedLearnerSeesThePapersNumbersAndEmptyBlocks) {
  const sim::Model m;
  DuelOptions extended;
  extended.preset = sim::ObservationPreset::kExtended;
  DuelEnv env(m, Role::kPursuit, Opponent::kStraight, 300.0, 3, extended);
  std::vector<float> lo, po, fellows;
  env.Observe(lo, po, fellows);
  ASSERT_EQ(lo.size(), static_cast<std::size_t>(sim::kExtendedObservationSize));
  EXPECT_TRUE(std::equal(env.observation().begin(), env.observation().end(), lo.begin()));
  EXPECT_TRUE(std::all_of(lo.begin() + sim::kObservationSize, lo.end(), [](float x) { return x == 0.0f; }));
  std::vector<Transition> t;
  env.Step(std::vector<int>{0}, {}, {}, t);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_TRUE(std::equal(lo.begin(), lo.end(), t[0].obs.begin()));
}

TEST(DuelEnv, BaitRewardForTheBaitRole) {
  const sim::Model m;
  DuelEnv env(m, Role::kBait, Opponent::kCircle, 300.0, 3);
  sim::Observation next{};
  const DuelEnv::StepResult r = env.Act(0, next);
  const sim::Engagement& e = env.engagement();
  EXPECT_NEAR(r.reward,
              sim::BaitReward(e.uav(0).state, e.uav(1).state, sim::Fate::kFlying, m.bait, m.interception.range_m),
              1e-6);
}

TEST(DuelEnv, TimeLimitIsNotTerminalAndResets) {
  const sim::Model m;
  DuelEnv env(m, Role::kPursuit, Opponent::kStraight, 5.0, 4);
  sim::Observation next{};
  DuelEnv::StepResult r;
  int steps = 0;
  do {
    r = env.Act(sim::ActionIndex(sim::Direction::kLeft, sim::Throttle::kHold), next);
    ++steps;
  } while (!r.done);
  EXPECT_EQ(steps, 5);
  EXPECT_FALSE(r.terminal);  // truncated: bootstrap from next_obs
  EXPECT_EQ(r.outcome, sim::Outcome::kStandoff);
  EXPECT_EQ(env.episodes_started(), 2);
  EXPECT_EQ(env.engagement().time_s(), 0.0);
}

TEST(DuelEnv, CrashingIsTerminalAndPunished) {
  sim::Model m;
  m.init.red_altitude_m = 3200.0;  // close to the floor: keep diving
  m.init.box_z_m = 2000.0;
  DuelEnv env(m, Role::kPursuit, Opponent::kStraight, 300.0, 5);
  sim::Observation next{};
  DuelEnv::StepResult r;
  do {
    r = env.Act(sim::ActionIndex(sim::Direction::kDive, sim::Throttle::kAccelerate), next);
  } while (!r.done);
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(r.outcome, sim::Outcome::kLose);
  EXPECT_EQ(r.reward, static_cast<float>(m.pursuit.r_punish));
}

TEST(DuelEnv, MixedDrawsEveryScriptedTarget) {
  const sim::Model m;
  DuelEnv env(m, Role::kPursuit, Opponent::kMixed, 2.0, 6);
  std::set<Opponent> seen;
  sim::Observation next{};
  for (int k = 0; k < 60; ++k) {
    seen.insert(env.current_opponent());
    env.Act(1, next);
  }
  EXPECT_EQ(seen, (std::set<Opponent>{Opponent::kStraight, Opponent::kCircle, Opponent::kRandom}));
}

TEST(DuelEnv, TheSelfPlayPoolFliesATrainedRedPolicyAsBlue) {
  const sim::Model m;
  const std::filesystem::path pursuer = std::filesystem::path(WINGMAN_SOURCE_DIR) / "models/pursuit.pt";
  DuelOptions pool;
  pool.self_play_share = 1.0;
  pool.self_play_models = {pursuer};
  DuelEnv env(m, Role::kPursuit, Opponent::kMatrix, 300.0, 4, pool);
  DuelEnv plain(m, Role::kPursuit, Opponent::kMatrix, 300.0, 4);
  ASSERT_EQ(env.self_play_now(), 0);
  EXPECT_EQ(plain.self_play_now(), -1);
  EXPECT_EQ(env.observation(), plain.observation());  // the same starts: a pool changes only who flies blue
  // blue flies the model as a NetworkPolicy would, looking at red
  NetworkPolicy reference(pursuer, "reference");
  std::vector<sim::Controls> controls(2);
  reference.Decide(env.engagement(), sim::Team::kBlue, controls);
  sim::Engagement expected = env.engagement();
  controls[0] = sim::ActionControls(3);
  expected.Step(controls);
  sim::Observation next{};
  env.Act(3, next);
  EXPECT_EQ(next, sim::Observe(expected.uav(0).state, expected.uav(1).state, m));
  // a missing model is one clear error
  pool.self_play_models = {"nothere.pt"};
  EXPECT_THROW(DuelEnv(m, Role::kPursuit, Opponent::kMatrix, 300.0, 4, pool), ModelError);
}

TEST(DuelEnv, SameSeedSameEpisodes) {
  const sim::Model m;
  DuelEnv a(m, Role::kPursuit, Opponent::kRandom, 300.0, 9), b(m, Role::kPursuit, Opponent::kRandom, 300.0, 9);
  sim::Observation na{}, nb{};
  for (int k = 0; k < 50; ++k) {
    const auto ra = a.Act(k % 15, na);
    const auto rb = b.Act(k % 15, nb);
    ASSERT_EQ(na, nb);
    ASSERT_EQ(ra.reward, rb.reward);
  }
}

TEST(DuelEnv, BehindTheShieldStepFliesTheLeastThreatenedActionAndRecordsIt) {
  const sim::Model m;
  DuelOptions shielded;
  shielded.shield = true;
  DuelEnv env(m, Role::kBait, Opponent::kMatrix, 300.0, 11, shielded);
  const int overridden = testing::CheckShieldedSteps(
      env, [&]() -> const sim::Engagement& { return env.engagement(); }, [] { return 0; },
      sim::ActionIndex(sim::Direction::kStraight, sim::Throttle::kHold), {}, 300);
  EXPECT_GT(overridden, 0);
}

TEST(DuelEnv, NamesParse) {
  EXPECT_EQ(ParseRole("bait"), Role::kBait);
  EXPECT_EQ(ParseOpponent("matrix"), Opponent::kMatrix);
  EXPECT_THROW(ParseRole("decoy"), std::invalid_argument);
  EXPECT_THROW(ParseOpponent("loop"), std::invalid_argument);
}

}  // namespace
}  // namespace wingman::rl
