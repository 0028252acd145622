#include "rl/shield_teacher.h"

#include <gtest/gtest.h>

#include <array>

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

// A depth-1 shield's model, and a duel with the blue 600 m on the red's tail at
// its height and faster: flying straight on is refused (an interception).
sim::Model DepthOneModel() {
  sim::Model m;
  m.shield.depth = 1;
  m.shield.margin_range_m = 0.0;
  return m;
}
sim::UavState RedAhead() {
  sim::UavState red;
  red.x_m = 0, red.y_m = 600, red.z_m = 7000, red.v_mps = 200;
  return red;
}
sim::UavState BlueOnTheTail() {
  sim::UavState blue;
  blue.x_m = 0, blue.y_m = 0, blue.z_m = 7000, blue.v_mps = 250;
  return blue;
}

TEST(ShieldTeacher, DecideNamesTheRefusalAndCountKeepsTheTally) {
  const sim::Model m = DepthOneModel();
  const sim::Engagement e(m, {1, 1}, 300.0, std::vector<sim::UavState>{RedAhead(), BlueOnTheTail()});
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

// learner.loss = imitation: every decision carries a label, the shield's choice
// for the network's own ranking, also where the proposal explored
TEST(ShieldTeacher, EveryDecisionIsLabelledWithTheShieldsChoiceForTheRanking) {
  const sim::Model m = DepthOneModel();
  const sim::UavState red = RedAhead();
  const sim::Engagement e(m, {1, 1}, 300.0, std::vector<sim::UavState>{red, BlueOnTheTail()});
  sim::SafetyShield shield;
  shield.Prepare(e);
  const int straight = sim::ActionIndex(sim::Direction::kStraight, sim::Throttle::kHold);
  std::array<float, sim::kActionCount> q{};
  q[straight] = 1.0f;  // the network's first choice
  config::TeacherConfig labelled;
  labelled.label_every_decision = true;
  ShieldTeacher teacher(m, Role::kPursuit, labelled);
  teacher.StartEpisode(1, 2);
  const int expected = shield.Decide(e, 0, q);
  ASSERT_NE(expected, straight);
  // greedy: the label is what the shield flew
  const ShieldTeacher::Decision greedy = teacher.Decide(shield, e, 0, straight, q, {});
  EXPECT_EQ(greedy.label, greedy.flown);
  EXPECT_EQ(greedy.label, expected);
  // far apart every action is safe: an exploring proposal flies, and the label
  // stays the ranking's first choice
  sim::UavState far_blue = BlueOnTheTail();
  far_blue.y_m = -30000;
  const sim::Engagement apart(m, {1, 1}, 300.0, std::vector<sim::UavState>{red, far_blue});
  sim::SafetyShield far_shield;
  far_shield.Prepare(apart);
  const int climb = sim::ActionIndex(sim::Direction::kClimb, sim::Throttle::kHold);
  const ShieldTeacher::Decision d = teacher.Decide(far_shield, apart, 0, climb, q, {});
  EXPECT_EQ(d.flown, climb);
  EXPECT_EQ(d.refused, -1);
  EXPECT_EQ(d.label, straight);
  // watched (the learner flies alone): the proposal flies, the label is the same
  const ShieldTeacher::Decision w = teacher.Watch(shield, e, 0, straight, q, {});
  EXPECT_EQ(w.flown, straight);
  EXPECT_EQ(w.label, expected);
  // without the setting no label is made
  ShieldTeacher plain(m, Role::kPursuit, {});
  plain.StartEpisode(1, 2);
  EXPECT_EQ(plain.Decide(shield, e, 0, straight, q, {}).label, -1);
}

}  // namespace
}  // namespace wingman::rl
