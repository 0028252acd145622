#include "sim/engagement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "sim/policy.h"
#include "sim/scripted.h"
#include "test_support.h"

namespace wingman::sim {
namespace {

using testing::Deg;
using testing::kPi;
using testing::Level;

const Controls kLevel{0.0, 1.0, 0.0};

Engagement Make(const Model& m, Scenario s, std::vector<UavState> starts, double limit = 60.0,
                Recording* rec = nullptr) {
  return Engagement(m, s, limit, std::move(starts), rec);
}

TEST(Engagement, InterceptionIsJudgedAtTheFirstSubstepInRange) {
  const Model m;
  // red 1000 m behind blue, closing at 100 m/s: in range (< 800 m) after 2.0 s + 1 substep
  Engagement e = Make(m, {1, 1}, {Level(0, 0, 7000, 0.0, 300.0), Level(0, 1000, 7000, 0.0, 200.0)});
  const std::vector<Controls> c{{0.0, 1.0, 0.0}, kLevel};
  while (!e.done()) e.Step(c);
  EXPECT_EQ(e.outcome(), Outcome::kWin);
  ASSERT_EQ(e.events().size(), 1u);
  const Event ev = e.events()[0];
  EXPECT_EQ(ev.kind, EventKind::kInterception);
  EXPECT_EQ(ev.by, 0);
  EXPECT_EQ(ev.target, 1);
  EXPECT_NEAR(ev.t_s, 2.1, 1e-9);  // judged at substeps, not at decisions
  EXPECT_NEAR(e.time_s(), 2.1, 1e-9);
  EXPECT_FALSE(e.uav(1).alive);
  EXPECT_TRUE(e.uav(0).alive);
  EXPECT_EQ(e.LastStepEvents().size(), 1u);
  EXPECT_EQ(FateOf(0, e.LastStepEvents()), Fate::kScored);
  EXPECT_EQ(FateOf(1, e.LastStepEvents()), Fate::kIntercepted);
}

TEST(Engagement, CollisionDestroysBoth) {
  const Model m;
  // head-on, 300 m apart at 200 m/s each: closer than 50 m within the first second
  Engagement e = Make(m, {1, 1}, {Level(0, 0, 7000, 0.0), Level(0, 300, 7000, kPi)});
  e.Step(std::vector<Controls>{kLevel, kLevel});
  EXPECT_TRUE(e.done());
  EXPECT_EQ(e.outcome(), Outcome::kStandoff);  // a simultaneous wipe-out
  ASSERT_EQ(e.events().size(), 2u);
  std::set<int> targets;
  for (const Event& ev : e.events()) {
    EXPECT_EQ(ev.kind, EventKind::kCollision);
    targets.insert(ev.target);
  }
  EXPECT_EQ(targets, (std::set<int>{0, 1}));
  EXPECT_EQ(FateOf(0, e.LastStepEvents()), Fate::kCrashed);
}

TEST(Engagement, CollisionsAreSweptBetweenSubsteps) {
  const Model m;
  // a head-on pass 40 m apart at 600 m/s closing: the substep samples fall 30 m
  // either side of the pass (50 m away, no collision), the swept test finds 40 m
  Engagement e = Make(m, {1, 1}, {Level(0, 0, 7000, 0.0, 300.0), Level(40, 330, 7000, kPi, 300.0)});
  e.Step(std::vector<Controls>{kLevel, kLevel});
  ASSERT_EQ(e.events().size(), 2u);
  EXPECT_EQ(e.events()[0].kind, EventKind::kCollision);
  EXPECT_NEAR(e.events()[0].t_s, 0.6, 1e-9);
  // 60 m apart laterally, they pass
  Engagement wide = Make(m, {1, 1}, {Level(0, 0, 7000, 0.0, 300.0), Level(60, 330, 7000, kPi, 300.0)});
  wide.Step(std::vector<Controls>{kLevel, kLevel});
  EXPECT_TRUE(wide.events().empty());
}

TEST(Engagement, TeammatesCollideToo) {
  const Model m;
  Engagement e =
      Make(m, {2, 1}, {Level(0, 0, 7000, Deg(90)), Level(200, 0, 7000, -Deg(90)), Level(0, 9000, 7000, 0.0)});
  e.Step(std::vector<Controls>{kLevel, kLevel, kLevel});
  EXPECT_EQ(e.outcome(), Outcome::kLose);
  EXPECT_EQ(e.AliveCount(Team::kRed), 0);
}

TEST(Engagement, LeavingTheAirspaceDestroysTheUav) {
  const Model m;
  UavState diving = Level(0, 0, 1030, 0.0);
  diving.gamma_rad = -Deg(30);
  Engagement e = Make(m, {1, 1}, {diving, Level(5000, 5000, 7000, 0.0)});
  e.Step(std::vector<Controls>{kLevel, kLevel});
  EXPECT_EQ(e.outcome(), Outcome::kLose);
  ASSERT_EQ(e.events().size(), 1u);
  EXPECT_EQ(e.events()[0].kind, EventKind::kOutOfBounds);
  EXPECT_EQ(e.events()[0].by, -1);
  EXPECT_EQ(e.events()[0].target, 0);
  EXPECT_LT(e.events()[0].t_s, 1.0);
}

TEST(Engagement, TimeLimitEndsInAStandoff) {
  const Model m;
  Engagement e = Make(m, {1, 1}, {Level(0, 0, 7000, 0.0), Level(0, -8000, 7000, kPi)}, 30.0);
  while (!e.done()) e.Step(std::vector<Controls>{kLevel, kLevel});
  EXPECT_EQ(e.outcome(), Outcome::kStandoff);
  EXPECT_EQ(e.decisions(), 30);
  EXPECT_DOUBLE_EQ(e.time_s(), 30.0);
  EXPECT_TRUE(e.events().empty());
}

TEST(Engagement, RemovedUavsStopMovingAndTheOthersFightOn) {
  const Model m;
  // red0 kills blue0 at once; blue1 is far away, so the engagement goes on
  Engagement e = Make(m, {1, 2}, {Level(0, 0, 7000, 0.0), Level(0, 600, 7000, 0.0), Level(9000, 9000, 7000, 0.0)});
  const std::vector<Controls> c(3, kLevel);
  e.Step(c);
  ASSERT_FALSE(e.uav(1).alive);
  EXPECT_FALSE(e.done());
  const UavState frozen = e.uav(1).state;
  for (int k = 0; k < 5; ++k) e.Step(c);
  EXPECT_EQ(e.uav(1).state.y_m, frozen.y_m);
  EXPECT_GT(e.uav(0).state.y_m, 1000.0);
  EXPECT_TRUE(e.LastStepEvents().empty());
}

TEST(Engagement, NonFiniteControlsEndCleanlyWithAFault) {
  const Model m;
  Engagement e = Make(m, {1, 1}, {Level(0, 0, 7000, 0.0), Level(5000, 5000, 7000, 0.0)});
  e.Step(std::vector<Controls>{{std::numeric_limits<double>::quiet_NaN(), 1.0, 0.0}, kLevel});
  EXPECT_TRUE(e.done());
  EXPECT_TRUE(e.numerical_fault());
  EXPECT_EQ(e.outcome(), Outcome::kStandoff);
  EXPECT_NE(e.fault_message().find("red0"), std::string::npos);
  EXPECT_NE(e.fault_message().find("expected finite"), std::string::npos);
}

TEST(Engagement, NonFiniteStateEndsCleanlyWithAFault) {
  const Model m;
  UavState broken = Level(0, 0, 7000, 0.0);
  broken.x_m = std::numeric_limits<double>::infinity();
  Engagement e = Make(m, {1, 1}, {broken, Level(5000, 5000, 7000, 0.0)});
  e.Step(std::vector<Controls>{kLevel, kLevel});
  EXPECT_TRUE(e.numerical_fault());
  EXPECT_NE(e.fault_message().find("non-finite"), std::string::npos);
}

TEST(Engagement, RecordingHasDecisionAndSubstepFramesWithoutRepeats) {
  const Model m;
  Recording rec;
  Engagement e = Make(m, {1, 1}, {Level(0, 0, 7000, 0.0, 300.0), Level(0, 1000, 7000, 0.0, 200.0)}, 60.0, &rec);
  while (!e.done()) e.Step(std::vector<Controls>{kLevel, kLevel});
  ASSERT_EQ(rec.uavs.size(), 2u);
  EXPECT_EQ(rec.uavs[0].name, "red0");
  EXPECT_EQ(rec.uavs[1].name, "blue0");
  int decision_frames = 0;
  for (std::size_t f = 0; f < rec.frames.size(); ++f) {
    decision_frames += rec.frames[f].decision ? 1 : 0;
    if (f > 0) {
      ASSERT_GT(rec.frames[f].t_s, rec.frames[f - 1].t_s);
    }
  }
  EXPECT_EQ(decision_frames, e.decisions() + 1);  // one per decision plus the end
  EXPECT_NEAR(rec.frames.back().t_s, 2.1, 1e-9);
  EXPECT_EQ(rec.frames.back().alive[1], 0);
  EXPECT_EQ(rec.frames.size(), 22u);  // every 0.1 s from 0 to 2.1
  EXPECT_EQ(rec.outcome, Outcome::kWin);
  EXPECT_EQ(rec.events.size(), 1u);
}

TEST(Engagement, AnyTeamSizes) {
  const Model m;
  for (Scenario s : {Scenario{1, 1}, Scenario{2, 1}, Scenario{3, 2}, Scenario{5, 4}}) {
    Engagement e(m, s, 20.0, 3);
    EXPECT_EQ(e.uav_count(), s.red_count + s.blue_count);
    EXPECT_EQ(e.AliveCount(Team::kRed), s.red_count);
    EXPECT_EQ(e.AliveCount(Team::kBlue), s.blue_count);
    EXPECT_EQ(e.UavName(s.red_count), "blue0");
    StraightPolicy a, b;
    RunEngagement(e, a, b, 3);
    EXPECT_TRUE(e.done());
  }
}

}  // namespace
}  // namespace wingman::sim

namespace wingman::sim {
namespace {

using testing::kPi;
using testing::Level;

TEST(EngagementSwitches, InterceptionsAtDecisionsOnlyWaitForTheDecisionInstant) {
  Model m;
  m.interception.at_decisions_only = true;
  // as InterceptionIsJudgedAtTheFirstSubstepInRange: in range from 2.1 s, judged at 3.0 s
  Engagement e(m, {1, 1}, 60.0, {Level(0, 0, 7000, 0.0, 300.0), Level(0, 1000, 7000, 0.0, 200.0)});
  const std::vector<Controls> c{{0.0, 1.0, 0.0}, {0.0, 1.0, 0.0}};
  while (!e.done()) e.Step(c);
  ASSERT_EQ(e.events().size(), 1u);
  EXPECT_NEAR(e.events()[0].t_s, 3.0, 1e-9);
  EXPECT_EQ(e.outcome(), Outcome::kWin);
}

// red0 and the blue collide head-on while red1 flies on far away
std::vector<UavState> CollisionIn2v1() {
  return {Level(0, 0, 7000, 0.0), Level(5000, 0, 7000, 0.0), Level(0, 300, 7000, kPi)};
}

TEST(EngagementSwitches, ACollisionWinsOnlyWhenEveryRemovalCounts) {
  Model m;
  Engagement counted(m, {2, 1}, 60.0, CollisionIn2v1());
  const std::vector<Controls> c(3, Controls{0.0, 1.0, 0.0});
  counted.Step(c);
  EXPECT_EQ(counted.outcome(), Outcome::kWin);  // the blue is gone, a red lives

  m.outcome.interceptions_only = true;
  Engagement literal(m, {2, 1}, 60.0, CollisionIn2v1());
  literal.Step(c);
  EXPECT_EQ(literal.outcome(), Outcome::kStandoff);  // the blue was not intercepted
  EXPECT_TRUE(literal.done());
}

TEST(EngagementSwitches, AnInterceptionStillWinsWithInterceptionsOnly) {
  Model m;
  m.outcome.interceptions_only = true;
  Engagement e(m, {1, 1}, 60.0, {Level(0, 0, 7000, 0.0, 300.0), Level(0, 1000, 7000, 0.0, 200.0)});
  const std::vector<Controls> c{{0.0, 1.0, 0.0}, {0.0, 1.0, 0.0}};
  while (!e.done()) e.Step(c);
  EXPECT_EQ(e.outcome(), Outcome::kWin);
}

TEST(RemovalCauses, EachKindOfRemovalIsNamed) {
  const Model m;
  Engagement e(m, {2, 1}, 60.0, CollisionIn2v1());
  e.Step(std::vector<Controls>(3, Controls{0.0, 1.0, 0.0}));
  ASSERT_EQ(e.events().size(), 2u);
  for (const Event& ev : e.events()) EXPECT_EQ(CauseOf(e, ev, -1), RemovalCause::kCollisionOpponent);

  Engagement mates(m, {2, 1}, 60.0, {Level(0, 0, 7000, 0.0), Level(0, 300, 7000, kPi), Level(9000, 0, 7000, 0.0)});
  mates.Step(std::vector<Controls>(3, Controls{0.0, 1.0, 0.0}));
  ASSERT_EQ(mates.events().size(), 2u);
  EXPECT_EQ(CauseOf(mates, mates.events()[0], 2), RemovalCause::kCollisionTeammate);

  const Event by_target{1.0, EventKind::kInterception, 2, 0};
  EXPECT_EQ(CauseOf(e, by_target, 2), RemovalCause::kInterceptedByTarget);
  EXPECT_EQ(CauseOf(e, by_target, 1), RemovalCause::kInterceptedByOther);
  EXPECT_EQ(CauseOf(e, by_target, -1), RemovalCause::kInterceptedByOther);
  const Event exit{1.0, EventKind::kOutOfBounds, -1, 0};
  EXPECT_EQ(CauseOf(e, exit, 2), RemovalCause::kAirspaceExit);
  EXPECT_EQ(RemovalCauseName(RemovalCause::kCollisionTeammate), "collision_teammate");
}

TEST(NearestOpponent, TheClosestLiveOpponentOrNone) {
  const Model m;
  Engagement e(m, {1, 2}, 60.0, {Level(0, 0, 7000, 0.0), Level(0, 9000, 7000, kPi), Level(0, 4000, 7000, kPi)});
  EXPECT_EQ(NearestOpponent(e, 0), 2);
  EXPECT_EQ(NearestOpponent(e, 1), 0);
  Engagement alone(m, {1, 1}, 60.0, {Level(0, 0, 7000, 0.0), Level(0, 300, 7000, kPi)});
  alone.Step(std::vector<Controls>(2, Controls{0.0, 1.0, 0.0}));  // both collide
  EXPECT_EQ(NearestOpponent(alone, 0), -1);
}

}  // namespace
}  // namespace wingman::sim
