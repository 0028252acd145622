#include "rl/shield_teacher.h"

#include <gtest/gtest.h>

#include "sim/actions.h"
#include "sim/shield.h"

namespace wingman::rl {
namespace {

TEST(ShieldTeacher, ALessonEndsAsTheShieldPredicts) {
  sim::Model m;
  m.pursuit.r_intercepted = -31.0;
  m.pursuit.r_punish = -37.0;
  config::TeacherConfig c;
  c.lesson = true;
  c.margin_refusal_reward = -4.0;
  const ShieldTeacher teacher(m, Role::kPursuit, c);
  EXPECT_FLOAT_EQ(teacher.LessonReward(sim::ThreatKind::kIntercepted), -31.0f);
  EXPECT_FLOAT_EQ(teacher.LessonReward(sim::ThreatKind::kCrash), -37.0f);
  EXPECT_FLOAT_EQ(teacher.LessonReward(sim::ThreatKind::kMargin), -4.0f);
  m.bait.r_intercepted = -11.0;
  EXPECT_FLOAT_EQ(ShieldTeacher(m, Role::kBait, c).LessonReward(sim::ThreatKind::kIntercepted), -11.0f);

  ObservationRow obs{};
  obs[0] = 0.25f;
  std::vector<Transition> out;
  teacher.Teach({3, 7, sim::ThreatKind::kIntercepted}, obs, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].action, 7);  // the refused proposal
  EXPECT_TRUE(out[0].terminal);
  EXPECT_FLOAT_EQ(out[0].reward, -31.0f);
  EXPECT_FLOAT_EQ(out[0].obs[0], 0.25f);
  EXPECT_EQ(out[0].refused, -1);
  teacher.Teach({3, -1, sim::ThreatKind::kNone}, obs, out);  // nothing refused: no lesson
  teacher.Teach({3, 7, sim::ThreatKind::kNone}, obs, out);   // refused with no prediction: none
  EXPECT_EQ(out.size(), 1u);
  c.lesson = false;
  ShieldTeacher(m, Role::kPursuit, c).Teach({3, 7, sim::ThreatKind::kCrash}, obs, out);
  EXPECT_EQ(out.size(), 1u);
}

TEST(ShieldTeacher, ALessonForCrashesOnlySkipsTheWorstCaseThreats) {
  config::TeacherConfig c;
  c.lesson = true;
  c.lesson_threats = config::LessonThreats::kCrashes;
  const ShieldTeacher teacher(sim::Model{}, Role::kPursuit, c);
  const ObservationRow obs{};
  std::vector<Transition> out;
  teacher.Teach({3, 7, sim::ThreatKind::kIntercepted}, obs, out);
  teacher.Teach({3, 7, sim::ThreatKind::kMargin}, obs, out);
  EXPECT_TRUE(out.empty());
  teacher.Teach({3, 7, sim::ThreatKind::kCrash}, obs, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FLOAT_EQ(out[0].reward, static_cast<float>(sim::Model{}.pursuit.r_punish));
}

TEST(ShieldTeacher, TheShieldLeavesOverTheAnnealingFraction) {
  config::TeacherConfig c;
  EXPECT_DOUBLE_EQ(ShieldProbability(c, 900, 1000), 1.0);  // no annealing
  c.anneal_fraction = 0.5;
  EXPECT_DOUBLE_EQ(ShieldProbability(c, 0, 1000), 1.0);
  EXPECT_DOUBLE_EQ(ShieldProbability(c, 250, 1000), 0.5);
  EXPECT_DOUBLE_EQ(ShieldProbability(c, 500, 1000), 0.0);
  EXPECT_DOUBLE_EQ(ShieldProbability(c, 900, 1000), 0.0);
}

TEST(ShieldTeacher, EachRedIsDrawnBehindTheShieldWithTheProbability) {
  ShieldTeacher teacher(sim::Model{}, Role::kPursuit, {});
  teacher.StartEpisode(5, 4);
  for (int id = 0; id < 4; ++id) EXPECT_TRUE(teacher.Shielded(id));
  teacher.set_probability(0.0);
  teacher.StartEpisode(5, 4);
  for (int id = 0; id < 4; ++id) EXPECT_FALSE(teacher.Shielded(id));
  teacher.set_probability(0.5);
  int shielded = 0;
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    teacher.StartEpisode(seed, 2);
    shielded += (teacher.Shielded(0) ? 1 : 0) + (teacher.Shielded(1) ? 1 : 0);
  }
  EXPECT_GT(shielded, 400);  // about 500 of 1000
  EXPECT_LT(shielded, 600);
}

TEST(ShieldTeacher, DecideNamesTheRefusalAndCountKeepsTheTally) {
  sim::Model m;
  m.shield.depth = 1;
  m.shield.margin_range_m = 0.0;
  sim::UavState red, blue;
  red.x_m = 0, red.y_m = 600, red.z_m = 7000, red.v_mps = 200;
  blue.x_m = 0, blue.y_m = 0, blue.z_m = 7000, blue.v_mps = 250;  // on red's tail
  const sim::Engagement e(m, {1, 1}, 300.0, std::vector<sim::UavState>{red, blue});
  sim::SafetyShield shield;
  shield.Prepare(e);
  ShieldTeacher teacher(m, Role::kPursuit, {});
  teacher.StartEpisode(1, 2);
  const int straight = sim::ActionIndex(sim::Direction::kStraight, sim::Throttle::kHold);
  const ShieldTeacher::Decision d = teacher.Decide(shield, e, 0, straight, {}, {});
  EXPECT_NE(d.flown, straight);
  EXPECT_EQ(d.refused, straight);
  EXPECT_EQ(d.kind, sim::ThreatKind::kIntercepted);
  teacher.Count(d);
  teacher.Count({straight});
  EXPECT_EQ(teacher.counts().decisions, 2);
  EXPECT_EQ(teacher.counts().overrides, 1);
  teacher.StartEpisode(2, 2);
  EXPECT_EQ(teacher.counts().decisions, 0);
}

}  // namespace
}  // namespace wingman::rl
