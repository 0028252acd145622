#include "team/allocation.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "sim/policy.h"
#include "sim/scripted.h"
#include "test_support.h"

namespace wingman::team {
namespace {

using sim::Role;
using testing::kPi;
using testing::Level;

sim::Engagement Make(const sim::Model& m, sim::Scenario s, std::vector<sim::UavState> starts) {
  return sim::Engagement(m, s, 300.0, std::move(starts));
}

sim::Engagement TwoVersusTwo(const sim::Model& m) { return Make(m, {2, 2}, testing::TwoVersusTwoStart()); }
sim::Engagement ThreeVersusTwo(const sim::Model& m) { return Make(m, {3, 2}, testing::ThreeVersusTwoStart()); }

TEST(Allocation, TwoVersusOneIsAllPursuit) {
  const sim::Model m;
  auto e = Make(m, {2, 1}, {Level(0, 0, 7000, 0), Level(1000, 0, 7000, 0), Level(500, 6000, 7000, 0)});
  const Assignment a = Allocate(e, sim::Team::kRed);
  EXPECT_EQ(a.pursuers, 2);
  EXPECT_EQ(a.baits, 0);
  EXPECT_EQ(a.role[0], Role::kPursuit);
  EXPECT_EQ(a.role[1], Role::kPursuit);
  EXPECT_EQ(a.target[0], 2);
  EXPECT_EQ(a.target[1], 2);
}

TEST(Allocation, TwoVersusTwoThePairWithTheBestPursuitScorePursues) {
  const sim::Model m;
  auto e = TwoVersusTwo(m);
  const Assignment a = Allocate(e, sim::Team::kRed);
  EXPECT_EQ(a.pursuers, 1);
  EXPECT_EQ(a.baits, 1);
  EXPECT_EQ(a.pursuit_target, 3);
  EXPECT_EQ(a.role[1], Role::kPursuit);
  EXPECT_EQ(a.target[1], 3);
  EXPECT_EQ(a.role[0], Role::kBait);
  EXPECT_EQ(a.target[0], 2);  // the bait takes the other blue
}

TEST(Allocation, ThreeVersusTwoTheBestTwoOnOneGroupPursues) {
  const sim::Model m;
  auto e = ThreeVersusTwo(m);
  const Assignment a = Allocate(e, sim::Team::kRed);
  EXPECT_EQ(a.pursuers, 2);
  EXPECT_EQ(a.baits, 1);
  EXPECT_EQ(a.pursuit_target, 3);
  EXPECT_EQ(a.target[0], 3);
  EXPECT_EQ(a.target[1], 3);
  EXPECT_EQ(a.role[2], Role::kBait);
  EXPECT_EQ(a.target[2], 4);
}

TEST(Allocation, SwitchesToAllPursuitOnceTheGroupHasFinished) {
  const sim::Model m;
  // 3v2 where red0 intercepts blue3 in the first substep
  auto e = Make(m, {3, 2},
                {Level(0, 0, 7000, 0), Level(1000, 0, 7000, 0), Level(20000, 0, 7000, kPi), Level(0, 600, 7000, 0),
                 Level(20000, -8000, 7000, kPi)});
  Allocator allocator;
  EXPECT_EQ(allocator.Update(e, sim::Team::kRed).baits, 1);
  e.Step(std::vector<sim::Controls>(5));
  ASSERT_FALSE(e.uav(3).alive);
  const Assignment& a = allocator.Update(e, sim::Team::kRed);  // a removal triggers it at once
  EXPECT_EQ(allocator.allocations(), 2);
  EXPECT_EQ(a.pursuers, 3);  // 3v1: three pursuers
  EXPECT_EQ(a.baits, 0);
  for (int r = 0; r < 3; ++r) EXPECT_EQ(a.target[r], 4);
}

TEST(Allocation, FixedRolesKeepTheBaitOnceTheGroupHasFinished) {
  const sim::Model m;
  // the 3v2 of the test above: red0 intercepts blue3 in the first substep
  auto e = Make(m, {3, 2},
                {Level(0, 0, 7000, 0), Level(1000, 0, 7000, 0), Level(20000, 0, 7000, kPi), Level(0, 600, 7000, 0),
                 Level(20000, -8000, 7000, kPi)});
  Allocator allocator(AllocationMode::kRolesFixedAtStart);
  const Assignment first = allocator.Update(e, sim::Team::kRed);
  EXPECT_EQ(first.baits, 1);
  EXPECT_EQ(first.role[2], Role::kBait);  // red0 and red1 sit behind blue3: red2 baits
  e.Step(std::vector<sim::Controls>(5));
  ASSERT_FALSE(e.uav(3).alive);
  const Assignment& a = allocator.Update(e, sim::Team::kRed);
  EXPECT_EQ(allocator.allocations(), 2);
  EXPECT_EQ(a.pursuers, 2);  // Table I would now make three pursuers; the roles stay
  EXPECT_EQ(a.baits, 1);
  EXPECT_EQ(a.role[2], Role::kBait);
  for (int r = 0; r < 3; ++r) EXPECT_EQ(a.target[r], 4);  // one blue left: the bait shares it
}

TEST(Allocation, FixedRolesGroupThePursuersAndGiveBaitsOtherBlues) {
  const sim::Model m;
  // red0 and red1 sit behind blue3; red2 is the bait by decree
  auto e = Make(m, {3, 2},
                {Level(0, 0, 7000, 0), Level(0, 400, 7000, 0), Level(20000, 9000, 7000, kPi), Level(1500, 200, 7000, 0),
                 Level(-20000, -9000, 7000, kPi)});
  const std::vector<Role> roles{Role::kPursuit, Role::kPursuit, Role::kBait, Role::kPursuit, Role::kPursuit};
  const Assignment a = AllocateTargets(e, sim::Team::kRed, roles);
  EXPECT_EQ(a.target[0], 3);
  EXPECT_EQ(a.target[1], 3);
  EXPECT_EQ(a.target[2], 4);
  EXPECT_EQ(a.pursuit_target, 3);
  EXPECT_EQ(a.pursuers, 2);
  EXPECT_EQ(a.baits, 1);
  // with two baits and one other blue the baits cannot have distinct blues
  const std::vector<Role> two_baits{Role::kPursuit, Role::kBait, Role::kBait, Role::kPursuit, Role::kPursuit};
  const Assignment b = AllocateTargets(e, sim::Team::kRed, two_baits);
  EXPECT_EQ(b.baits, 2);
  EXPECT_GE(b.target[1], 3);
  EXPECT_GE(b.target[2], 3);
}

TEST(Allocation, ObservationsSplitByRoleAgainstTheAssignedTarget) {
  const sim::Model m;
  auto e = Make(m, {3, 2},
                {Level(0, 0, 7000, 0), Level(0, 400, 7000, 0), Level(20000, 9000, 7000, kPi), Level(1500, 200, 7000, 0),
                 Level(-20000, -9000, 7000, kPi)});
  const Assignment a = AllocateTargets(e, sim::Team::kRed,
                                       {Role::kPursuit, Role::kPursuit, Role::kBait, Role::kPursuit, Role::kPursuit});
  ObservationsByRole o;
  ObserveAssignedTargets(e, sim::Team::kRed, a, o);
  ASSERT_EQ(o.ids[0], (std::vector<int>{0, 1}));
  ASSERT_EQ(o.ids[1], (std::vector<int>{2}));
  ASSERT_EQ(o.obs[0].size(), 2u * sim::kObservationSize);
  const sim::Observation bait = sim::Observe(e.uav(2).state, e.uav(4).state, m);
  EXPECT_TRUE(std::equal(bait.begin(), bait.end(), o.obs[1].begin()));
  EXPECT_EQ(BaitCount(2, 1), 0);
  EXPECT_EQ(BaitCount(2, 2), 1);
  EXPECT_EQ(BaitCount(3, 2), 1);
  EXPECT_EQ(BaitCount(4, 3), 2);
}

// The decisions at which `allocator` re-ran over `decisions` steps of a 2v2 where no UAV
// is removed (every UAV flies straight and level, the blues far apart).
std::vector<int> AllocationDecisions(const sim::Model& m, Allocator& allocator, int decisions) {
  auto e =
      Make(m, {2, 2},
           {Level(0, 0, 7000, 0), Level(5000, 0, 7000, 0), Level(0, 15000, 7000, kPi), Level(5000, 9000, 7000, 0)});
  std::vector<int> when;
  std::vector<sim::Controls> c(4);
  for (int k = 0; k < decisions; ++k) {
    const int before = allocator.allocations();
    allocator.Update(e, sim::Team::kRed);
    if (allocator.allocations() > before) when.push_back(e.decisions());
    e.Step(c);
  }
  return when;
}

TEST(Allocation, ReallocatesEveryTenDecisions) {
  const sim::Model m;
  Allocator allocator;
  EXPECT_EQ(AllocationDecisions(m, allocator, 25), (std::vector<int>{0, 10, 20}));
}

TEST(Allocation, ReallocatesAtTheConfiguredPeriod) {
  sim::Model m;
  m.allocation.period_decisions = 4;
  Allocator allocator(AllocationMode::kNearestPursuit);
  EXPECT_EQ(AllocationDecisions(m, allocator, 10), (std::vector<int>{0, 4, 8}));
}

// A slow 2-on-1 (120 m/s, as the turning fights that bleed to the 100 m/s floor): blue2 at
// the origin flying +y with red0 1 km ahead on its nose (outside its reach), red1 600 m off its wing and a
// little behind (the blue's nose 99 degrees off it); both reds nearest to blue2.
std::vector<sim::UavState> SlowTwoOnOne(double red1_x_m = 600, double red1_y_m = -100, double v_mps = 120) {
  return {Level(0, 1000, 7000, 0, v_mps), Level(red1_x_m, red1_y_m, 7000, 0, v_mps), Level(0, 0, 7000, 0, v_mps)};
}

TEST(Allocation, ExtendTakesTheRedTheBlueIsNotOnOutOfASlowFight) {
  const sim::Model m;
  auto slow = Make(m, {2, 1}, SlowTwoOnOne());
  ExtendRoles extend;
  const Assignment a = extend.Allocate(slow, sim::Team::kRed);
  EXPECT_EQ(a.role[0], Role::kPursuit);  // the blue is on red0: it stays engaged
  EXPECT_EQ(a.role[1], Role::kBait);     // red1, off the blue's nose, leaves (the free fighter)
  EXPECT_EQ(a.target[1], 2);
  EXPECT_EQ(a.pursuers, 1);
  EXPECT_EQ(a.baits, 1);
  // one red out per blue: it stays out while it is near and has not been out long
  EXPECT_FALSE(extend.ChangeDue(slow, a, sim::Team::kRed));
  EXPECT_EQ(extend.Allocate(slow, sim::Team::kRed).role, a.role);
  // 3 km from the blue it comes back in (ChangeDue says the roles change now)
  auto far = Make(m, {2, 1}, SlowTwoOnOne(0, -3100));
  EXPECT_TRUE(extend.ChangeDue(far, a, sim::Team::kRed));
  const Assignment back = extend.Allocate(far, sim::Team::kRed);
  EXPECT_EQ(back.role[1], Role::kPursuit);
  EXPECT_EQ(back.baits, 0);
}

TEST(Allocation, ExtendLeavesFastFarAndNoseOnFightsAlone) {
  const sim::Model m;
  auto expect_no_one_leaves = [](const sim::Model& model, std::vector<sim::UavState> starts, const char* what) {
    auto e = Make(model, {2, 1}, std::move(starts));
    ExtendRoles extend;
    const Assignment a = extend.Allocate(e, sim::Team::kRed);
    EXPECT_EQ(a.role, NearestPursuit(e, sim::Team::kRed).role) << what;
    EXPECT_EQ(a.target, NearestPursuit(e, sim::Team::kRed).target) << what;
  };
  expect_no_one_leaves(m, SlowTwoOnOne(600, -100, 250), "a fast fight");
  expect_no_one_leaves(m, SlowTwoOnOne(1800, -100), "red1 outside the fight's 1 500 m");
  expect_no_one_leaves(m, SlowTwoOnOne(600, 300), "the blue's nose 63 degrees off red1");
  sim::Model narrow;
  narrow.allocation.extend_leave_rad = testing::Deg(100);
  expect_no_one_leaves(narrow, SlowTwoOnOne(), "the nose 99 degrees off, 100 asked");
  // each red nearest to its own blue: no fight of two on one
  auto duels = Make(m, {2, 2},
                    {Level(0, 1000, 7000, 0, 120), Level(8000, 1000, 7000, 0, 120), Level(0, 0, 7000, 0, 120),
                     Level(8000, 0, 7000, 0, 120)});
  ExtendRoles extend;
  EXPECT_EQ(extend.Allocate(duels, sim::Team::kRed).baits, 0);
}

// Flies every UAV of `e` straight and level for `decisions` decision periods: the
// formation, and so the fight's geometry, stays as it is while the clock runs.
void FlyStraight(sim::Engagement& e, int decisions) {
  const std::vector<sim::Controls> level(e.uav_count(), sim::Controls{0.0, 1.0, 0.0});
  for (int k = 0; k < decisions; ++k) e.Step(level);
}

TEST(Allocation, ExtendWaitsForAFightSeenAtAnAllocationAndComesBackInTime) {
  sim::Model m;
  m.allocation.extend_after_s = 5.0;
  auto slow = Make(m, {2, 1}, SlowTwoOnOne());
  ExtendRoles extend;
  const Assignment first = extend.Allocate(slow, sim::Team::kRed);
  EXPECT_EQ(first.baits, 0);  // the fight is seen now; 5 s must pass
  FlyStraight(slow, 4);
  EXPECT_FALSE(extend.ChangeDue(slow, first, sim::Team::kRed));
  FlyStraight(slow, 1);
  EXPECT_TRUE(extend.ChangeDue(slow, first, sim::Team::kRed));
  const Assignment out = extend.Allocate(slow, sim::Team::kRed);
  EXPECT_EQ(out.role[1], Role::kBait);
  // out for extend_max_s (20 s) without getting 3 km away: back in, and the clock restarts
  FlyStraight(slow, 19);
  EXPECT_FALSE(extend.ChangeDue(slow, out, sim::Team::kRed));
  FlyStraight(slow, 1);
  EXPECT_TRUE(extend.ChangeDue(slow, out, sim::Team::kRed));
  EXPECT_EQ(extend.Allocate(slow, sim::Team::kRed).baits, 0);
  FlyStraight(slow, 5);
  EXPECT_EQ(extend.Allocate(slow, sim::Team::kRed).baits, 1);
}

TEST(Allocation, ExtendForgetsItsFightsOnReset) {
  const sim::Model m;
  auto slow = Make(m, {2, 1}, SlowTwoOnOne());
  ExtendRoles extend;
  EXPECT_FALSE(extend.ChangeDue(slow, NearestPursuit(slow, sim::Team::kRed), sim::Team::kRed));  // nothing allocated
  EXPECT_EQ(extend.Allocate(slow, sim::Team::kRed).baits, 1);
  // the blue's nose now 63 degrees off red1: an out red stays out, a new one would not leave
  auto nose_on = Make(m, {2, 1}, SlowTwoOnOne(600, 300));
  ExtendRoles kept = extend;
  EXPECT_EQ(kept.Allocate(nose_on, sim::Team::kRed).baits, 1);
  extend.Reset();
  EXPECT_FALSE(extend.ChangeDue(slow, NearestPursuit(slow, sim::Team::kRed), sim::Team::kRed));
  EXPECT_EQ(extend.Allocate(nose_on, sim::Team::kRed).baits, 0);
}

TEST(Allocation, TheExtendAllocatorChangesRolesOffItsSchedule) {
  sim::Model m;
  m.allocation.extend_after_s = 5.0;
  auto slow = Make(m, {2, 1}, SlowTwoOnOne());
  Allocator allocator(AllocationMode::kExtend);
  EXPECT_EQ(allocator.Update(slow, sim::Team::kRed).baits, 0);
  for (int k = 1; k <= 5; ++k) {
    FlyStraight(slow, 1);
    const Assignment& a = allocator.Update(slow, sim::Team::kRed);
    EXPECT_EQ(a.baits, k == 5 ? 1 : 0) << "decision " << k;  // the fight's 5 s, not the 10-decision period
  }
  EXPECT_EQ(allocator.allocations(), 2);
}

TEST(Allocation, TheAllocatorRunsEachModesRule) {
  const sim::Model m;
  // each start tells the mode's rule apart from the others the allocator knows
  auto e = Make(m, {2, 2}, testing::BlueOnRedZerosTailStart(1000, 0));
  auto expect_runs = [](AllocationMode mode, const sim::Engagement& at, const Assignment& rule) {
    Allocator allocator(mode);
    const Assignment a = allocator.Update(at, sim::Team::kRed);
    EXPECT_EQ(a.role, rule.role);
    EXPECT_EQ(a.target, rule.target);
  };
  expect_runs(AllocationMode::kTableI, e, Allocate(e, sim::Team::kRed));
  expect_runs(AllocationMode::kNearestPursuit, e, NearestPursuit(e, sim::Team::kRed));
  EXPECT_NE(Allocate(e, sim::Team::kRed).role, NearestPursuit(e, sim::Team::kRed).role);
  auto slow = Make(m, {2, 1}, SlowTwoOnOne());
  expect_runs(AllocationMode::kExtend, slow, ExtendRoles().Allocate(slow, sim::Team::kRed));
  EXPECT_NE(ExtendRoles().Allocate(slow, sim::Team::kRed).role, NearestPursuit(slow, sim::Team::kRed).role);
}

TEST(Allocation, OnlyTheNetworkBaitModesNeedABaitModel) {
  EXPECT_TRUE(NeedsBaitModel(AllocationMode::kTableI));
  EXPECT_TRUE(NeedsBaitModel(AllocationMode::kRolesFixedAtStart));
  EXPECT_FALSE(NeedsBaitModel(AllocationMode::kNearestPursuit));
  EXPECT_FALSE(NeedsBaitModel(AllocationMode::kExtend));  // its free fighter flies the drag manoeuvre
}

TEST(Allocation, GeneralRuleForLargerTeams) {
  const sim::Model m;
  sim::Engagement e(m, sim::Scenario{5, 3}, 300.0, 11);
  const Assignment a = Allocate(e, sim::Team::kRed);
  EXPECT_EQ(a.baits, 2);  // min(m - 1, n - 1)
  EXPECT_EQ(a.pursuers, 3);
  std::vector<int> bait_targets;
  for (int r = 0; r < 5; ++r) {
    ASSERT_GE(a.target[r], 5);
    if (a.role[r] == Role::kPursuit)
      EXPECT_EQ(a.target[r], a.pursuit_target);
    else
      bait_targets.push_back(a.target[r]);
  }
  ASSERT_EQ(bait_targets.size(), 2u);
  EXPECT_NE(bait_targets[0], bait_targets[1]);
  EXPECT_NE(bait_targets[0], a.pursuit_target);
  // 1v2: a lone red pursues
  sim::Engagement lone(m, sim::Scenario{1, 2}, 300.0, 12);
  EXPECT_EQ(Allocate(lone, sim::Team::kRed).pursuers, 1);
}

TEST(Allocation, SixteenVersusSixteenGivesEveryBaitItsOwnBlue) {
  const sim::Model m;
  sim::Engagement e(m, sim::Scenario{16, 16}, 300.0, 3);
  const Assignment a = Allocate(e, sim::Team::kRed);
  EXPECT_EQ(a.baits, 15);
  EXPECT_EQ(a.pursuers, 1);
  std::vector<int> targets;
  for (int r = 0; r < 16; ++r) targets.push_back(a.target[r]);
  std::sort(targets.begin(), targets.end());
  EXPECT_EQ(std::adjacent_find(targets.begin(), targets.end()), targets.end()) << "two reds share a blue";
  EXPECT_GE(targets.front(), 16);
}

TEST(Allocation, NearestPursuitIgnoresRoles) {
  const sim::Model m;
  auto e = TwoVersusTwo(m);
  const Assignment a = NearestPursuit(e, sim::Team::kRed);
  EXPECT_EQ(a.baits, 0);
  EXPECT_EQ(a.target[0], 3);  // blue3 is nearer to red0 too (5.1 km vs 15 km)
  EXPECT_EQ(a.target[1], 3);
}

}  // namespace
}  // namespace wingman::team
