#include "rl/team_env.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "shield_checks.h"
#include "sim/actions.h"
#include "sim/observation.h"
#include "sim/reward.h"

namespace wingman::rl {
namespace {

std::vector<sim::Observation> Rows(const std::vector<float>& flat) {
  std::vector<sim::Observation> rows(flat.size() / sim::kObservationSize);
  for (std::size_t k = 0; k < rows.size(); ++k)
    std::copy_n(flat.begin() + static_cast<std::ptrdiff_t>(k * sim::kObservationSize), sim::kObservationSize,
                rows[k].begin());
  return rows;
}

TEST(TeamEnv, LearnersAreTheTrainedRoleObservingTheirTargets) {
  const sim::Model m;
  struct Case {
    Role role;
    sim::Scenario scenario;
    std::size_t learners, partners;
  };
  for (const Case& c :
       {Case{Role::kPursuit, {2, 1}, 2, 0}, Case{Role::kPursuit, {2, 2}, 1, 1}, Case{Role::kPursuit, {3, 2}, 2, 1},
        Case{Role::kBait, {3, 2}, 1, 2}, Case{Role::kBait, {2, 2}, 1, 1}}) {
    const TeamEnv env(m, c.role, {c.scenario}, 300.0, 5);
    SCOPED_TRACE(c.scenario.Name());
    ASSERT_EQ(env.learners().size(), c.learners);
    ASSERT_EQ(env.partners().size(), c.partners);
    std::vector<float> lo, po, fellows;
    env.Observe(lo, po, fellows);
    const std::vector<sim::Observation> rows = Rows(lo);
    ASSERT_EQ(rows.size(), c.learners);
    ASSERT_EQ(po.size(), c.partners * sim::kObservationSize);
    const sim::Engagement& e = env.engagement();
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const int id = env.learners()[k];
      EXPECT_EQ(env.assignment().role[id], c.role);
      EXPECT_EQ(rows[k], sim::Observe(e.uav(id).state, e.uav(env.assignment().target[id]).state, m));
    }
  }
}

TEST(TeamEnv, EachRoleObservesItsPresetAndTransitionsKeepTheLearnersRows) {
  const sim::Model m;
  // an extended pursuer learning beside a paper-preset bait, 3v2: two learners, one partner
  const team::RolePresets presets = {sim::ObservationPreset::kExtended, sim::ObservationPreset::kPaper};
  TeamEnvOptions options;
  options.presets = presets;
  TeamEnv env(m, Role::kPursuit, {sim::Scenario{3, 2}}, 300.0, 5, options);
  std::vector<float> lo, po, fellows;
  env.Observe(lo, po, fellows);
  const std::size_t wide = sim::kExtendedObservationSize;
  ASSERT_EQ(lo.size(), 2 * wide);
  ASSERT_EQ(po.size(), 1u * sim::kObservationSize);
  const std::vector<int> learners = env.learners();
  const team::Assignment before = env.assignment();
  std::vector<float> expected(wide);
  for (std::size_t k = 0; k < learners.size(); ++k) {
    sim::ObserveInto(env.engagement(), learners[k], before.target[learners[k]], presets[0], expected);
    EXPECT_TRUE(std::equal(expected.begin(), expected.end(), lo.begin() + static_cast<std::ptrdiff_t>(k * wide)));
    EXPECT_EQ(lo[k * wide + 23], 1.0f);  // 3v2: every red has a teammate
  }
  std::vector<Transition> t;
  env.Step(std::vector<int>(2, 0), std::vector<int>(1, 0), {}, t);
  ASSERT_EQ(t.size(), 2u);
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_TRUE(
        std::equal(t[k].obs.begin(), t[k].obs.begin() + wide, lo.begin() + static_cast<std::ptrdiff_t>(k * wide)));
    sim::ObserveInto(env.engagement(), learners[k], before.target[learners[k]], presets[0], expected);
    EXPECT_TRUE(std::equal(expected.begin(), expected.end(), t[k].next_obs.begin()));
  }
}

TEST(TeamEnv, OneTransitionPerLearnerWithItsRoleReward) {
  const sim::Model m;
  TeamEnv env(m, Role::kPursuit, {{3, 2}}, 300.0, 8);
  std::vector<float> lo, po, fellows;
  env.Observe(lo, po, fellows);
  const std::vector<sim::Observation> before = Rows(lo);
  const std::vector<int> learners = env.learners();
  const team::Assignment assignment = env.assignment();
  const std::vector<int> la(learners.size(), sim::ActionIndex(sim::Direction::kStraight, sim::Throttle::kHold));
  const std::vector<int> pa(env.partners().size(), 0);
  std::vector<Transition> t;
  const EpisodeStep r = env.Step(la, pa, {}, t);
  ASSERT_FALSE(r.done);
  ASSERT_EQ(t.size(), learners.size());
  const sim::Engagement& e = env.engagement();
  double sum = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const int id = learners[k], target = assignment.target[id];
    EXPECT_EQ(t[k].obs, ToRow(before[k]));
    EXPECT_EQ(t[k].action, la[k]);
    EXPECT_FALSE(t[k].terminal);
    EXPECT_NEAR(t[k].reward, StepReward(Role::kPursuit, e, id, target), 1e-6);
    EXPECT_EQ(t[k].next_obs, ToRow(sim::Observe(e.uav(id).state, e.uav(target).state, m)));
    sum += t[k].reward;
  }
  EXPECT_NEAR(r.episode_reward, sum / static_cast<double>(t.size()), 1e-6);  // per learner UAV
}

TEST(TeamEnv, EpisodesEndAndRestartWithTerminalsOnlyAtRemovals) {
  const sim::Model m;
  TeamEnv env(m, Role::kPursuit, {{2, 1}, {2, 2}, {3, 2}}, 120.0, 11);
  sim::Rng rng(3);
  int episodes = 0, terminals = 0;
  std::set<int> sizes;
  for (int step = 0; step < 6000 && episodes < 12; ++step) {
    sizes.insert(env.engagement().uav_count());
    const std::size_t learners = env.learners().size();
    const int removed_before = env.engagement().uav_count() - env.engagement().AliveCount(sim::Team::kRed) -
                               env.engagement().AliveCount(sim::Team::kBlue);
    std::vector<int> la(learners), pa(env.partners().size(), 0);
    for (int& a : la) a = static_cast<int>(rng.UniformInt(sim::kActionCount));
    std::vector<Transition> t;
    const int decisions = env.engagement().decisions();
    const EpisodeStep r = env.Step(la, pa, {}, t);
    ASSERT_EQ(t.size(), learners);
    for (const Transition& x : t) terminals += x.terminal ? 1 : 0;
    if (r.done) {
      ++episodes;
      EXPECT_EQ(env.engagement().decisions(), 0);  // a fresh episode
    } else {
      EXPECT_EQ(env.engagement().decisions(), decisions + 1);
      const int removed_after = env.engagement().uav_count() - env.engagement().AliveCount(sim::Team::kRed) -
                                env.engagement().AliveCount(sim::Team::kBlue);
      if (removed_after == removed_before) {
        for (const Transition& x : t) EXPECT_FALSE(x.terminal);
      }
    }
  }
  EXPECT_GE(episodes, 12);
  EXPECT_GT(terminals, 0);
  EXPECT_EQ(sizes.size(), 3u);  // all three scenarios were drawn
}

// With roles fixed (the paper's training) a removal never changes a role; with
// AllocationMode::kTableI it is Table I's allocation of the engagement as it now stands.
TEST(TeamEnv, RolesAreFixedOrReallocatedAsEvaluationDoes) {
  const sim::Model m;
  for (const bool reallocate : {false, true}) {
    SCOPED_TRACE(reallocate);
    TeamEnvOptions options;
    options.allocation = reallocate ? team::AllocationMode::kTableI : team::AllocationMode::kRolesFixedAtStart;
    TeamEnv env(m, Role::kPursuit, {{2, 2}, {3, 2}}, 300.0, 17, options);
    sim::Rng rng(5);
    int checked = 0, switched = 0;
    std::vector<sim::Role> start = env.assignment().role;
    for (int step = 0; step < 20000 && checked < 10; ++step) {
      const int alive = env.engagement().AliveCount(sim::Team::kRed) + env.engagement().AliveCount(sim::Team::kBlue);
      std::vector<int> la(env.learners().size()), pa(env.partners().size());
      for (int& a : la) a = static_cast<int>(rng.UniformInt(sim::kActionCount));
      for (int& a : pa) a = static_cast<int>(rng.UniformInt(sim::kActionCount));
      std::vector<Transition> t;
      const EpisodeStep r = env.Step(la, pa, {}, t);
      if (r.done) {
        start = env.assignment().role;
        continue;
      }
      const sim::Engagement& e = env.engagement();
      if (e.AliveCount(sim::Team::kRed) + e.AliveCount(sim::Team::kBlue) == alive) continue;
      ++checked;  // a removal: the allocation just re-ran
      const team::Assignment table_i = team::Allocate(e, sim::Team::kRed);
      for (int id : e.TeamIds(sim::Team::kRed)) {
        if (!e.uav(id).alive) continue;
        const sim::Role expected = reallocate ? table_i.role[id] : start[id];
        EXPECT_EQ(env.assignment().role[id], expected);
        switched += env.assignment().role[id] != start[id] ? 1 : 0;
      }
    }
    EXPECT_EQ(checked, 10);
    if (!reallocate) {
      EXPECT_EQ(switched, 0);
    }
  }
}

// With no roles (schedule.multi_roles = none) every red learns as a pursuer of the blue
// the `team` spec would give it, the nearest live one, and no red flies the partner.
TEST(TeamEnv, WithoutRolesEveryRedLearnsToPursueItsNearestBlue) {
  sim::Model m;
  m.allocation.period_decisions = 1;  // re-allocated at every decision, so always the nearest now
  TeamEnvOptions options;
  options.allocation = team::AllocationMode::kNearestPursuit;
  TeamEnv env(m, Role::kPursuit, {{2, 2}, {3, 2}}, 300.0, 23, options);
  sim::Rng rng(3);
  int episodes = 0;
  for (int step = 0; step < 4000 && episodes < 6; ++step) {
    const sim::Engagement& e = env.engagement();
    EXPECT_TRUE(env.partners().empty());
    // the nearest live blue from the states themselves, not from the allocator's own helper
    auto range_sq = [&](int a, int b) {
      const sim::UavState &p = e.uav(a).state, &q = e.uav(b).state;
      return (p.x_m - q.x_m) * (p.x_m - q.x_m) + (p.y_m - q.y_m) * (p.y_m - q.y_m) + (p.z_m - q.z_m) * (p.z_m - q.z_m);
    };
    std::vector<int> live;
    for (int id : e.TeamIds(sim::Team::kRed))
      if (e.uav(id).alive) live.push_back(id);
    EXPECT_EQ(env.learners(), live);
    for (int id : live) {
      EXPECT_EQ(env.assignment().role[id], sim::Role::kPursuit);
      const int target = env.assignment().target[id];
      ASSERT_GE(target, 0);
      EXPECT_TRUE(e.uav(target).alive && e.uav(target).team == sim::Team::kBlue);
      for (int blue : e.TeamIds(sim::Team::kBlue)) {
        if (e.uav(blue).alive) {
          EXPECT_LE(range_sq(id, target), range_sq(id, blue)) << "red " << id << " at step " << step;
        }
      }
    }
    std::vector<int> la(env.learners().size());
    for (int& a : la) a = static_cast<int>(rng.UniformInt(sim::kActionCount));
    std::vector<Transition> t;
    if (env.Step(la, {}, {}, t).done) ++episodes;
  }
  EXPECT_GE(episodes, 2);
}

// The paper's literal "one agent in training status": in 3v2 and 2v1 one of the
// two pursuers learns, the other is a fellow; only the learner makes transitions.
TEST(TeamEnv, ASingleLearnerLeavesItsFellowsOutOfTheTransitions) {
  const sim::Model m;
  TeamEnvOptions single;
  single.single_learner = true;
  TeamEnv env(m, Role::kPursuit, {{3, 2}}, 300.0, 8, single), all(m, Role::kPursuit, {{3, 2}}, 300.0, 8);
  ASSERT_EQ(all.learners().size(), 2u);
  ASSERT_EQ(env.learners(), std::vector<int>{all.learners()[0]});  // the lowest id
  ASSERT_EQ(env.fellows(), std::vector<int>{all.learners()[1]});
  std::vector<float> lo, po, fo, all_lo, all_po, all_fo;
  env.Observe(lo, po, fo);
  all.Observe(all_lo, all_po, all_fo);
  EXPECT_TRUE(all_fo.empty());
  // the same rows, split: the fellow's is the second pursuer's
  EXPECT_EQ(lo, std::vector<float>(all_lo.begin(), all_lo.begin() + sim::kObservationSize));
  EXPECT_EQ(fo, std::vector<float>(all_lo.begin() + sim::kObservationSize, all_lo.end()));
  EXPECT_EQ(po, all_po);
  std::vector<Transition> t, all_t;
  const int straight = sim::ActionIndex(sim::Direction::kStraight, sim::Throttle::kHold);
  env.Step(std::vector<int>{straight}, std::vector<int>(1, straight), std::vector<int>{straight}, t);
  all.Step(std::vector<int>(2, straight), std::vector<int>(1, straight), {}, all_t);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].next_obs, all_t[0].next_obs);  // the same flight: only who learns differs
  EXPECT_THROW(env.Step(std::vector<int>{straight}, std::vector<int>(1, straight), {}, t), std::invalid_argument);
}

TEST(TeamEnv, SameSeedSameEpisodes) {
  const sim::Model m;
  TeamEnv a(m, Role::kBait, {{2, 2}, {3, 2}}, 300.0, 21), b(m, Role::kBait, {{2, 2}, {3, 2}}, 300.0, 21);
  for (int step = 0; step < 200; ++step) {
    std::vector<int> la(a.learners().size(), step % sim::kActionCount), pa(a.partners().size(), 3);
    std::vector<Transition> ta, tb;
    const EpisodeStep ra = a.Step(la, pa, {}, ta), rb = b.Step(la, pa, {}, tb);
    ASSERT_EQ(ta.size(), tb.size());
    for (std::size_t k = 0; k < ta.size(); ++k) ASSERT_EQ(ta[k].next_obs, tb[k].next_obs);
    ASSERT_EQ(ra.episode_reward, rb.episode_reward);
  }
}

TEST(TeamEnv, RejectsNoScenarioAndWrongActionCounts) {
  const sim::Model m;
  EXPECT_THROW(TeamEnv(m, Role::kPursuit, {}, 300.0, 1), std::invalid_argument);
  TeamEnv env(m, Role::kPursuit, {{2, 2}}, 300.0, 1);
  std::vector<Transition> t;
  EXPECT_THROW(env.Step(std::vector<int>{}, std::vector<int>{0}, {}, t), std::invalid_argument);
}

TEST(TeamEnv, BehindTheShieldALearnerFliesItsProposalWhenSafeElseTheBestQSafeAction) {
  const sim::Model m;
  TeamEnvOptions options;
  options.shield = true;
  TeamEnv env(m, Role::kPursuit, {{1, 1}}, 300.0, 7, options);
  std::vector<float> q(sim::kActionCount);
  for (int a = 0; a < sim::kActionCount; ++a) q[a] = static_cast<float>(a);  // the highest index preferred
  const int overridden = testing::CheckShieldedSteps(
      env, [&]() -> const sim::Engagement& { return env.engagement(); }, [&] { return env.learners().at(0); },
      sim::ActionIndex(sim::Direction::kStraight, sim::Throttle::kHold), q, 300);
  EXPECT_GT(overridden, 0);  // the matrix game's blue does threaten a red flying straight on
}

TEST(TeamEnv, ATeachingShieldStoresEachRefusedProposalAsItsLesson) {
  const sim::Model m;
  TeamEnvOptions options;
  options.shield = true;
  options.teacher.lesson = true;
  TeamEnv env(m, Role::kPursuit, {{1, 1}}, 300.0, 7, options);
  const int proposed = sim::ActionIndex(sim::Direction::kStraight, sim::Throttle::kHold);
  int lessons = 0, refusals = 0;
  std::int64_t counted = 0;
  std::vector<Transition> t;
  for (int step = 0; step < 300; ++step) {
    t.clear();
    const EpisodeStep r = env.Step(std::vector<int>{proposed}, {}, {}, t);
    ASSERT_GE(t.size(), 1u);
    ASSERT_LE(t.size(), 2u);
    const Transition& flown = t[0];
    if (flown.action == proposed) {
      EXPECT_EQ(flown.refused, -1);
      EXPECT_EQ(t.size(), 1u);
    } else {
      EXPECT_EQ(flown.refused, proposed);  // named for the large-margin loss
      EXPECT_EQ(flown.preferred, flown.action);
      ++refusals;
    }
    if (t.size() == 2) {  // the lesson: the proposal, terminal, from the same observation
      ++lessons;
      EXPECT_EQ(t[1].action, proposed);
      EXPECT_TRUE(t[1].terminal);
      EXPECT_LT(t[1].reward, 0.0f);
      EXPECT_EQ(t[1].obs, flown.obs);
    }
    if (r.done) counted += r.shield_overrides;
  }
  EXPECT_GT(lessons, 0);
  EXPECT_LE(lessons, refusals);
  EXPECT_LE(counted, refusals);
}

TEST(TeamEnv, AnAnnealedShieldThatHasLeftFliesTheProposals) {
  const sim::Model m;
  TeamEnvOptions options;
  options.shield = true;
  options.teacher.lesson = true;
  TeamEnv env(m, Role::kPursuit, {{2, 1}}, 60.0, 7, options);
  env.SetShieldProbability(0.0);  // from the next episode on
  const std::vector<int> proposed(2, sim::ActionIndex(sim::Direction::kStraight, sim::Throttle::kHold));
  std::vector<Transition> t;
  bool restarted = false;
  for (int step = 0; step < 400; ++step) {
    t.clear();
    const std::vector<int> actions(env.learners().size(), proposed[0]);
    const EpisodeStep r = env.Step(actions, {}, {}, t);
    if (restarted) {
      for (const Transition& x : t) {
        EXPECT_EQ(x.action, proposed[0]);
        EXPECT_EQ(x.refused, -1);
      }
      EXPECT_EQ(r.shield_decisions, 0);
    }
    restarted = restarted || r.done;
  }
  EXPECT_TRUE(restarted);
}

TEST(TeamEnv, AWatchingShieldLabelsTheProposalsItWouldHaveRefused) {
  const sim::Model m;
  TeamEnvOptions options;
  options.shield = true;
  options.teacher.lesson = true;  // no lesson for a proposal that is flown anyway
  options.teacher.shadow = true;
  TeamEnv env(m, Role::kPursuit, {{1, 1}}, 300.0, 7, options);
  env.SetShieldProbability(0.0);
  const int proposed = sim::ActionIndex(sim::Direction::kStraight, sim::Throttle::kHold);
  std::vector<Transition> t;
  int labelled = 0;
  bool restarted = false;
  for (int step = 0; step < 400; ++step) {
    t.clear();
    const EpisodeStep r = env.Step(std::vector<int>{proposed}, {}, {}, t);
    if (restarted) {
      ASSERT_EQ(t.size(), 1u);
      EXPECT_EQ(t[0].action, proposed);  // flown alone
      if (t[0].refused >= 0) {
        ++labelled;
        EXPECT_EQ(t[0].refused, proposed);
        EXPECT_NE(t[0].preferred, proposed);
      }
    }
    restarted = restarted || r.done;
  }
  EXPECT_GT(labelled, 0);
}

TEST(TeamEnv, WithoutTheShieldTheLearnersFlyTheirProposals) {
  const sim::Model m;
  TeamEnv env(m, Role::kPursuit, {{1, 1}}, 300.0, 7);
  const int proposed = sim::ActionIndex(sim::Direction::kStraight, sim::Throttle::kHold);
  std::vector<Transition> t;
  for (int step = 0; step < 300; ++step) {
    t.clear();
    env.Step(std::vector<int>{proposed}, {}, {}, t);
    ASSERT_EQ(t.size(), 1u);
    ASSERT_EQ(t[0].action, proposed) << "step " << step;
  }
}

}  // namespace
}  // namespace wingman::rl
