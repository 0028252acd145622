#include "rl/agent_env.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "rl/duel_env.h"
#include "sim/actions.h"
#include "sim/matrix_game.h"
#include "sim/rng.h"
#include "sim/scripted.h"

namespace wingman::rl {
namespace {

/// Flies action (decision index + UAV id) % 15: a deterministic, varied red.
class CyclingPolicy final : public sim::Policy {
 public:
  std::string Name() const override { return "cycling"; }
  void Decide(const sim::Engagement& e, sim::Team team, std::span<sim::Controls> controls) override {
    for (int i : e.TeamIds(team))
      if (e.uav(i).alive) controls[i] = sim::ActionControls(Action(e, i));
  }
  static int Action(const sim::Engagement& e, int id) {
    return (static_cast<int>(e.time_s() + 0.5) + id) % sim::kActionCount;
  }
};

std::vector<int> CyclingActions(const AgentEnv& env) {
  std::vector<int> actions(env.possible_agents().size(), -1);
  for (int r : env.agents()) actions[r] = CyclingPolicy::Action(env.engagement(), r);
  return actions;
}

TEST(AgentEnv, FliesTheEngagementThatRunEngagementFlies) {
  const sim::Model m;
  AgentEnvConfig c;
  c.scenario = {3, 2};
  c.time_limit_s = 200.0;
  c.record = true;
  AgentEnv env(m, c, std::make_unique<sim::MatrixGamePolicy>());
  env.Reset(9001);
  while (!env.done()) env.Step(CyclingActions(env));

  sim::Recording expected;
  sim::Engagement e(m, c.scenario, c.time_limit_s, 9001, &expected);
  CyclingPolicy red;
  sim::MatrixGamePolicy blue;
  sim::RunEngagement(e, red, blue, 9001);
  const sim::Recording& got = env.recording();
  ASSERT_EQ(got.frames.size(), expected.frames.size());
  for (std::size_t f = 0; f < got.frames.size(); ++f) {
    for (std::size_t k = 0; k < got.uavs.size(); ++k) {
      ASSERT_EQ(got.frames[f].states[k].x_m, expected.frames[f].states[k].x_m) << "frame " << f << " uav " << k;
      ASSERT_EQ(got.frames[f].states[k].psi_rad, expected.frames[f].states[k].psi_rad);
      ASSERT_EQ(got.frames[f].alive[k], expected.frames[f].alive[k]);
    }
  }
  EXPECT_EQ(got.outcome, expected.outcome);
  EXPECT_EQ(got.events.size(), expected.events.size());
  EXPECT_EQ(got.labels.size() + 1, got.series_values.size());  // labels per decision; series from t = 0
}

TEST(AgentEnv, RolesAndTargetsAreTheAllocatorsAndObservationsMatch) {
  const sim::Model m;
  AgentEnvConfig c;
  c.scenario = {3, 2};
  AgentEnv env(m, c, std::make_unique<sim::StraightPolicy>());
  env.Reset(5);
  team::Allocator allocator;
  const team::Assignment a = allocator.Update(env.engagement(), sim::Team::kRed);
  ASSERT_EQ(env.agents(), (std::vector<int>{0, 1, 2}));
  int baits = 0;
  for (int r : env.agents()) {
    EXPECT_EQ(env.role(r), a.role[r]);
    EXPECT_EQ(env.target(r), a.target[r]);
    const sim::Observation expected =
        sim::Observe(env.engagement().uav(r).state, env.engagement().uav(a.target[r]).state, m);
    ASSERT_EQ(env.observation(r).size(), expected.size());
    EXPECT_TRUE(std::equal(expected.begin(), expected.end(), env.observation(r).begin()));
    baits += a.role[r] == sim::Role::kBait;
  }
  EXPECT_EQ(baits, 1);
}

TEST(AgentEnv, FixedRoleObservesTheNearestOpponentAndIsRewardedAsThatRole) {
  const sim::Model m;
  AgentEnvConfig c;
  c.fixed_role = sim::Role::kBait;
  AgentEnv env(m, c, std::make_unique<sim::StraightPolicy>());
  env.Reset(3);
  EXPECT_EQ(env.role(0), sim::Role::kBait);
  EXPECT_EQ(env.target(0), 1);
  const std::vector<int> actions = {4};
  const AgentEnv::StepResult& r = env.Step(actions);
  EXPECT_EQ(r.reward[0], StepReward(sim::Role::kBait, env.engagement(), 0, 1));
}

TEST(AgentEnv, TruncatesAtTheTimeLimitAndTerminatesOnElimination) {
  const sim::Model m;
  AgentEnvConfig c;
  c.time_limit_s = 3.0;
  AgentEnv env(m, c, std::make_unique<sim::StraightPolicy>());
  env.Reset(1);
  const std::vector<int> level = {sim::kActionCount / 2};
  for (int k = 0; k < 2; ++k) EXPECT_FALSE(env.Step(level).done);
  const AgentEnv::StepResult& r = env.Step(level);
  EXPECT_TRUE(r.done);
  EXPECT_TRUE(r.truncated[0]);
  EXPECT_FALSE(r.terminated[0]);
  EXPECT_TRUE(env.agents().empty());
  EXPECT_THROW(env.Step(level), std::logic_error);

  // a red that loses every red UAV: terminated, not truncated
  AgentEnvConfig duel;
  duel.time_limit_s = 300.0;
  AgentEnv fight(m, duel, std::make_unique<sim::MatrixGamePolicy>());
  for (std::uint64_t seed = 1; seed < 50; ++seed) {
    fight.Reset(seed);
    const AgentEnv::StepResult* s = nullptr;
    while (!fight.done()) s = &fight.Step(CyclingActions(fight));
    if (fight.engagement().outcome() == sim::Outcome::kStandoff) continue;
    EXPECT_TRUE(s->terminated[0]);
    EXPECT_FALSE(s->truncated[0]);
    return;
  }
  FAIL() << "no duel ended by a removal";
}

TEST(AgentEnv, RefusesBadActionsWithoutChangingAnything) {
  const sim::Model m;
  AgentEnvConfig c;
  c.scenario = {2, 1};
  AgentEnv env(m, c, std::make_unique<sim::StraightPolicy>());
  env.Reset(2);
  const std::vector<int> too_few = {1};
  const std::vector<int> out_of_range = {1, 15};
  const std::vector<int> missing = {1, -1};
  EXPECT_THROW(env.Step(too_few), std::invalid_argument);
  EXPECT_THROW(env.Step(out_of_range), std::invalid_argument);
  EXPECT_THROW(env.Step(missing), std::invalid_argument);
  EXPECT_EQ(env.engagement().time_s(), 0.0);
  try {
    env.Step(out_of_range);
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "red1: action 15, expected an integer in [0, 15)");
  }
  AgentEnvConfig negative;
  negative.time_limit_s = -1.0;
  EXPECT_THROW(AgentEnv(m, negative, std::make_unique<sim::StraightPolicy>()), std::invalid_argument);
  EXPECT_THROW(env.observation(2), std::out_of_range);  // a blue is no agent
}

}  // namespace
}  // namespace wingman::rl
