#include "sim/shield.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sim/rng.h"
#include "test_support.h"

namespace wingman::sim {
namespace {

using testing::Deg;
using testing::kPi;
using testing::Level;

Engagement Make(const Model& m, Scenario s, std::vector<UavState> starts) {
  return Engagement(m, s, 300.0, std::move(starts));
}

const int kStraightHold = ActionIndex(Direction::kStraight, Throttle::kHold);

TEST(SafetyShield, FarFromEveryOpponentNothingIsThreatened) {
  const Model m;
  const Engagement e = Make(m, {1, 1}, {Level(0, 0, 7000, 0.0), Level(0, 20000, 7000, kPi)});
  SafetyShield shield;
  shield.Prepare(e);
  const ThreatCounts t = shield.Threats(e, 0);
  for (int i = 0; i < kActionCount; ++i) EXPECT_EQ(t[i], 0) << ActionName(i);
  // so the preference alone decides
  std::vector<float> preference(kActionCount, 0.0f);
  preference[11] = 1.0f;
  EXPECT_EQ(SafetyShield::Choose(preference, t), 11);
}

TEST(SafetyShield, ABlueOnTheTailThreatensFlyingStraightOn) {
  Model m;
  m.shield.depth = 1;
  m.shield.margin_range_m = 0.0;
  // blue 600 m behind red, same heading: red is inside the blue's interception zone now
  const Engagement e = Make(m, {1, 1}, {Level(0, 600, 7000, 0.0, 200.0), Level(0, 0, 7000, 0.0, 250.0)});
  SafetyShield shield;
  shield.Prepare(e);
  const ThreatCounts t = shield.Threats(e, 0);
  EXPECT_GT(t[kStraightHold], 0);
  // whatever it flies, the shield picks one of the least threatened actions
  std::vector<float> preference(kActionCount, 0.0f);
  preference[kStraightHold] = 5.0f;
  const int chosen = SafetyShield::Choose(preference, t);
  EXPECT_EQ(t[chosen], *std::min_element(t.begin(), t.end()));
}

TEST(SafetyShield, WithNoSafeActionTheMatrixGameRanksTheLeastThreatened) {
  Model m;
  m.shield.depth = 1;
  m.shield.margin_range_m = 0.0;
  m.shield.matrix_game_when_unsafe = true;
  // the blue 600 m behind the red, as above: no action is safe
  const Engagement e = Make(m, {1, 1}, {Level(0, 600, 7000, 0.0, 200.0), Level(0, 0, 7000, 0.0, 250.0)});
  SafetyShield shield;
  shield.Prepare(e);
  const ThreatCounts t = shield.Threats(e, 0);
  const int fewest = *std::min_element(t.begin(), t.end());
  ASSERT_GT(fewest, 0);
  ActionRollouts own, opp;
  own.Compute(e.uav(0).state, m);
  opp.Compute(e.uav(1).state, m);
  const ActionRollouts* opponents[] = {&opp};
  const Scores scores = MatrixGame(m).Score(own, opponents);
  int expected = -1;
  for (int i = 0; i < kActionCount; ++i)
    if (t[i] == fewest && (expected < 0 || scores[i] > scores[expected])) expected = i;
  std::vector<float> preference(kActionCount, 0.0f);
  for (int i = 0; i < kActionCount; ++i) preference[i] = i == expected ? -1.0f : 1.0f;  // against it
  EXPECT_EQ(shield.Decide(e, 0, preference), expected);
  // without the option the preference ranks them
  m.shield.matrix_game_when_unsafe = false;
  const Engagement plain = Make(m, {1, 1}, {e.uav(0).state, e.uav(1).state});
  SafetyShield by_preference;
  by_preference.Prepare(plain);
  EXPECT_EQ(by_preference.Decide(plain, 0, preference), SafetyShield::Choose(preference, t));
  ASSERT_GT(std::count(t.begin(), t.end(), fewest), 1);  // so the two rankings can differ
  EXPECT_NE(by_preference.Decide(plain, 0, preference), expected);
}

TEST(SafetyShield, WhenSomeActionIsSafeThePreferenceDecidesEvenWithTheMatrixGameOption) {
  Model m;
  m.shield.matrix_game_when_unsafe = true;
  const Engagement e = Make(m, {1, 1}, {Level(0, 0, 7000, 0.0), Level(0, 20000, 7000, kPi)});
  SafetyShield shield;
  shield.Prepare(e);
  std::vector<float> preference(kActionCount, 0.0f);
  preference[11] = 1.0f;
  EXPECT_EQ(shield.Decide(e, 0, preference), 11);
}

TEST(SafetyShield, TheAirspaceMarginFlagsAClimbThatCanNoLongerPushOverBelowTheCeiling) {
  // climbing at 0.4 rad and 300 m/s, 600 m below the ceiling, no opponent near: pushing
  // over at -2 g takes about 240 m of climb, so every action that keeps climbing for
  // another second ends where levelling off reaches the last 300 m under the ceiling
  UavState red = Level(0, 0, 12400, 0.0, 300.0);
  red.gamma_rad = 0.4;
  Model m;
  m.shield.airspace_margin_m = 0.0;
  const Engagement without = Make(m, {1, 1}, {red, Level(0, 30000, 7000, kPi)});
  SafetyShield plain;
  plain.Prepare(without);
  const ThreatCounts before = plain.Threats(without, 0);
  m.shield.airspace_margin_m = 300.0;
  const Engagement with = Make(m, {1, 1}, {red, Level(0, 30000, 7000, kPi)});
  SafetyShield margin;
  margin.Prepare(with);
  const ThreatCounts after = margin.Threats(with, 0);
  const int climb = ActionIndex(Direction::kClimb, Throttle::kAccelerate);
  const int dive = ActionIndex(Direction::kDive, Throttle::kHold);
  EXPECT_EQ(before[climb], 0);  // the one-period rollouts alone still see it inside
  EXPECT_GT(after[climb], 0);
  EXPECT_EQ(after[dive], 0);  // pushing over now still levels off in time
  for (int i = 0; i < kActionCount; ++i) EXPECT_GE(after[i], before[i]) << ActionName(i);
}

TEST(SafetyShield, LeavingTheAirspaceIsWorseThanAnyOpponentThreat) {
  Model m;
  UavState red = Level(0, 0, 1800, 0.0, 250.0);
  red.gamma_rad = -Deg(45);  // diving at the floor: a climb still pulls out, a dive no longer
  const Engagement e = Make(m, {1, 1}, {red, Level(0, 30000, 7000, kPi)});
  SafetyShield shield;
  shield.Prepare(e);
  const ThreatCounts t = shield.Threats(e, 0);
  const int dive = ActionIndex(Direction::kDive, Throttle::kAccelerate);
  const int climb = ActionIndex(Direction::kClimb, Throttle::kHold);
  EXPECT_EQ(t[dive], kActionCount + 1);  // one opponent: 15 pairs, plus one
  std::vector<float> preference(kActionCount, 0.0f);
  preference[dive] = 10.0f;
  EXPECT_NE(SafetyShield::Choose(preference, t), dive);
  EXPECT_LT(t[climb], t[dive]);
}

TEST(SafetyShield, GivesWayToATeammateThatAlreadyChose) {
  Model m;
  // two reds head-on 300 m apart, the blue far away
  const Engagement e = Make(m, {2, 1}, {Level(0, 0, 7000, 0.0), Level(0, 300, 7000, kPi), Level(0, 30000, 7000, kPi)});
  std::vector<int> chosen = {-1, kStraightHold, -1};
  SafetyShield shield;
  shield.Prepare(e);
  EXPECT_EQ(shield.Threats(e, 0, chosen)[kStraightHold], kActionCount + 1);
  EXPECT_EQ(shield.Threats(e, 0)[kStraightHold], 0);  // no teammate decided yet

  m.shield.teammates = false;
  const Engagement off =
      Make(m, {2, 1}, {Level(0, 0, 7000, 0.0), Level(0, 300, 7000, kPi), Level(0, 30000, 7000, kPi)});
  SafetyShield blind;
  blind.Prepare(off);
  EXPECT_EQ(blind.Threats(off, 0, chosen)[kStraightHold], 0);
}

TEST(SafetyShield, TiesGoToThePreferenceThenTheLowestIndex) {
  ThreatCounts t{};
  t.fill(3);
  t[4] = 1;
  t[9] = 1;
  std::vector<float> preference(kActionCount, 0.0f);
  preference[2] = 9.0f;  // most preferred, but more threatened
  preference[9] = 1.0f;
  EXPECT_EQ(SafetyShield::Choose(preference, t), 9);
  preference[9] = 0.0f;
  EXPECT_EQ(SafetyShield::Choose(preference, t), 4);
}

TEST(SafetyShield, KindNamesWhatItPredictsForARefusedAction) {
  Model m;
  m.shield.depth = 1;
  m.shield.margin_range_m = 0.0;
  // the blue 600 m behind the red: flying straight on is an interception
  const Engagement tail = Make(m, {1, 1}, {Level(0, 600, 7000, 0.0, 200.0), Level(0, 0, 7000, 0.0, 250.0)});
  SafetyShield shield;
  shield.Prepare(tail);
  EXPECT_EQ(shield.Kind(tail, 0, kStraightHold), ThreatKind::kIntercepted);
  // far from everyone: nothing
  const Engagement far = Make(m, {1, 1}, {Level(0, 0, 7000, 0.0), Level(0, 30000, 7000, kPi)});
  shield.Prepare(far);
  EXPECT_EQ(shield.Kind(far, 0, kStraightHold), ThreatKind::kNone);
  // diving at the floor: a crash
  UavState low = Level(0, 0, 1800, 0.0, 250.0);
  low.gamma_rad = -Deg(45);
  const Engagement floor = Make(m, {1, 1}, {low, Level(0, 30000, 7000, kPi)});
  shield.Prepare(floor);
  EXPECT_EQ(shield.Kind(floor, 0, ActionIndex(Direction::kDive, Throttle::kAccelerate)), ThreatKind::kCrash);
  // into a teammate that already chose: a crash
  const Engagement mates =
      Make(m, {2, 1}, {Level(0, 0, 7000, 0.0), Level(0, 300, 7000, kPi), Level(0, 30000, 7000, kPi)});
  shield.Prepare(mates);
  const std::vector<int> chosen = {-1, kStraightHold, -1};
  EXPECT_EQ(shield.Kind(mates, 0, kStraightHold, chosen), ThreatKind::kCrash);
  // climbing into the ceiling's margin: a margin only
  UavState climbing = Level(0, 0, 12400, 0.0, 300.0);
  climbing.gamma_rad = 0.4;
  const Engagement ceiling = Make(m, {1, 1}, {climbing, Level(0, 30000, 7000, kPi)});
  shield.Prepare(ceiling);
  EXPECT_EQ(shield.Kind(ceiling, 0, ActionIndex(Direction::kClimb, Throttle::kAccelerate)), ThreatKind::kMargin);
}

TEST(SafetyShield, DecideCountsItsDecisionsAndOverrides) {
  Model m;
  m.shield.depth = 1;
  m.shield.margin_range_m = 0.0;
  const Engagement tail = Make(m, {1, 1}, {Level(0, 600, 7000, 0.0, 200.0), Level(0, 0, 7000, 0.0, 250.0)});
  const Engagement far = Make(m, {1, 1}, {Level(0, 0, 7000, 0.0), Level(0, 30000, 7000, kPi)});
  std::vector<float> preference(kActionCount, 0.0f);
  preference[kStraightHold] = 1.0f;
  SafetyShield shield;
  shield.Prepare(far);
  EXPECT_EQ(shield.Decide(far, 0, preference), kStraightHold);
  shield.Prepare(tail);
  EXPECT_NE(shield.Decide(tail, 0, preference), kStraightHold);
  EXPECT_EQ(shield.tally().decisions, 2);
  EXPECT_EQ(shield.tally().overrides, 1);
  shield.ResetTally();
  EXPECT_EQ(shield.tally().decisions, 0);
}

// Each step of look-ahead (and the margin) only adds threats: on random close
// encounters, depth 2 flags every pair depth 1 flags, and the margin more still.
TEST(SafetyShield, DeeperLookAheadOnlyAddsThreats) {
  Rng rng(77);
  Model one, two, margin;
  one.shield.depth = 1;
  one.shield.margin_range_m = 0.0;
  two.shield.depth = 2;
  two.shield.margin_range_m = 0.0;
  margin.shield.margin_range_m = 1500.0;
  margin.shield.margin_antenna_train_rad = Deg(30);
  int more_deep = 0, more_margin = 0;
  for (int trial = 0; trial < 40; ++trial) {
    UavState red = Level(0, 0, rng.Uniform(3000, 11000), rng.Uniform(-kPi, kPi), rng.Uniform(120, 300));
    UavState blue = Level(rng.Uniform(-1500, 1500), rng.Uniform(-1500, 1500), red.z_m + rng.Uniform(-300, 300),
                          rng.Uniform(-kPi, kPi), rng.Uniform(120, 300));
    std::vector<ThreatCounts> t;
    for (const Model* m : {&one, &two, &margin}) {
      const Engagement e = Make(*m, {1, 1}, {red, blue});
      SafetyShield shield;
      shield.Prepare(e);
      t.push_back(shield.Threats(e, 0));
    }
    for (int i = 0; i < kActionCount; ++i) {
      ASSERT_GE(t[1][i], t[0][i]) << "trial " << trial << " action " << i;
      ASSERT_GE(t[2][i], t[1][i]) << "trial " << trial << " action " << i;
      more_deep += t[1][i] > t[0][i] ? 1 : 0;
      more_margin += t[2][i] > t[1][i] ? 1 : 0;
    }
  }
  EXPECT_GT(more_deep, 0);
  EXPECT_GT(more_margin, 0);
}

// Decide searches the actions in the preference's order and stops at the first
// safe one; it must decide as the full threat counts do, on many close states
// (depths 1 and 2, teammates that chose, ties, and states where nothing is safe).
TEST(SafetyShield, TheSearchDecidesAsTheFullThreatCounts) {
  Rng rng(2411);
  int refused = 0, none_safe = 0, first_safe = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Model m;
    m.shield.depth = 1 + trial % 2;
    m.shield.matrix_game_when_unsafe = trial % 4 < 2;
    const auto near = [&](double x, double y, double z) {
      UavState s = Level(x + rng.Uniform(-1500, 1500), y + rng.Uniform(-1500, 1500), z, rng.Uniform(-kPi, kPi),
                         rng.Uniform(120, 290));
      s.gamma_rad = rng.Uniform(-0.6, 0.6);
      return s;
    };
    const double z = rng.Uniform(1600, 12400);  // near the floor and the ceiling too
    const Engagement e = Make(m, {2, 2}, {near(0, 0, z), near(0, 600, z), near(900, 0, z), near(0, -900, z)});
    std::vector<float> preference(kActionCount);
    for (float& p : preference) p = static_cast<float>(rng.UniformInt(4));  // ties
    const std::vector<int> chosen = {-1, static_cast<int>(rng.UniformInt(kActionCount)), -1, -1};
    SafetyShield search, counts;
    search.Prepare(e);
    counts.Prepare(e);
    const ThreatCounts t = counts.Threats(e, 0, chosen);
    const int fewest = *std::min_element(t.begin(), t.end());
    const int decided = search.Decide(e, 0, preference, chosen);
    if (fewest > 0 && m.shield.matrix_game_when_unsafe) {
      EXPECT_EQ(t[decided], fewest) << "trial " << trial;  // the matrix game ranks among the least threatened
    } else {
      EXPECT_EQ(decided, SafetyShield::Choose(preference, t)) << "trial " << trial;
    }
    none_safe += fewest > 0 ? 1 : 0;
    refused += static_cast<int>(search.tally().overrides);
    first_safe += fewest == 0 && search.tally().overrides == 0 ? 1 : 0;
  }
  // the states cover every path
  EXPECT_GT(none_safe, 20);
  EXPECT_GT(refused, 40);
  EXPECT_GT(first_safe, 40);
}

TEST(SafetyShield, APreferenceWithANaNIsDecidedByTheFullCounts) {
  const Model m;
  const Engagement e = Make(m, {1, 1}, {Level(0, 0, 7000, 0.0), Level(0, 20000, 7000, kPi)});
  SafetyShield shield;
  shield.Prepare(e);
  std::vector<float> preference(kActionCount, 0.0f);
  preference[3] = std::numeric_limits<float>::quiet_NaN();
  preference[7] = 1.0f;
  EXPECT_EQ(shield.Decide(e, 0, preference), SafetyShield::Choose(preference, shield.Threats(e, 0)));
}

// The depth-2 threat counts, written out from their definition with no shortcut
// (no pruning of far pairs, no early exit), for airspace_margin_m = 0.
ThreatCounts DepthTwoThreatsByDefinition(const Engagement& e, const Model& m) {
  Model game_model = m;
  game_model.matrix_game.plain = false;
  const MatrixGame game(game_model);
  InterceptionParams zone = m.interception;
  zone.range_m = m.shield.margin_range_m;
  zone.antenna_train_max_rad = m.shield.margin_antenna_train_rad;
  const InterceptionTest margin(zone);
  const auto threat_next_period = [&](const ActionRollouts& own, int i2, const ActionRollouts& opp, int j2) {
    const PeriodEvent event = game.FirstEvent(own, i2, opp, j2);
    if (event == PeriodEvent::kIntercepted || event == PeriodEvent::kCollision) return true;
    return event == PeriodEvent::kNone && m.shield.margin_range_m > 0.0 && margin(opp.End(j2), own.End(i2));
  };
  ActionRollouts own;
  own.Compute(e.uav(0).state, game_model);
  ThreatCounts threats{};
  int pairs = 0;
  for (int k = 1; k < e.uav_count(); ++k) {
    if (e.uav(k).team == Team::kRed || !e.uav(k).alive) continue;
    pairs += kActionCount;
    ActionRollouts opp;
    opp.Compute(e.uav(k).state, game_model);
    for (int i = 0; i < kActionCount; ++i) {
      ActionRollouts own_next;
      own_next.Compute(own.End(i), game_model);
      for (int j = 0; j < kActionCount; ++j) {
        const PeriodEvent event = game.FirstEvent(own, i, opp, j);
        bool threat = event == PeriodEvent::kIntercepted || event == PeriodEvent::kCollision;
        if (event == PeriodEvent::kNone) {
          ActionRollouts opp_next;
          opp_next.Compute(opp.End(j), game_model);
          bool doomed = true;
          for (int i2 = 0; i2 < kActionCount && doomed; ++i2) {
            if (own_next.LeavesAirspace(i2)) continue;
            bool threatened = false;
            for (int j2 = 0; j2 < kActionCount; ++j2)
              threatened = threatened || threat_next_period(own_next, i2, opp_next, j2);
            doomed = threatened;
          }
          threat = doomed;
        }
        if (!own.LeavesAirspace(i)) threats[i] += threat ? 1 : 0;
      }
    }
  }
  for (int i = 0; i < kActionCount; ++i)
    if (own.LeavesAirspace(i)) threats[i] = pairs + 1;
  return threats;
}

TEST(SafetyShield, DepthTwoCountsAreTheirDefinitionNearAndFar) {
  Rng rng(7);
  int far_pairs = 0, threatened = 0;
  for (int trial = 0; trial < 32; ++trial) {
    Model m;
    m.shield.depth = 2;
    m.shield.airspace_margin_m = 0.0;
    m.shield.margin_range_m = trial % 3 == 0 ? 0.0 : 2000.0;
    // one blue within 1 km, the other up to 6 km away: some pairs inside the matrix game's pruning distance, some
    // beyond it
    const auto at = [&](double range_m) {
      // heading roughly at the red (at the origin), or anywhere
      const double bearing = rng.Uniform(-kPi, kPi), off = rng.Uniform(-0.6, 0.6);
      const double heading = rng.Uniform01() < 0.5 ? bearing + kPi + off : rng.Uniform(-kPi, kPi);
      UavState s = Level(range_m * std::sin(bearing), range_m * std::cos(bearing), 7000.0 + rng.Uniform(-400, 400),
                         heading, rng.Uniform(150, 290));
      s.gamma_rad = rng.Uniform(-0.4, 0.4);
      return s;
    };
    const UavState red = at(0.0);
    const double r1 = rng.Uniform(300, 1000), r2 = rng.Uniform(1000, 6000);
    far_pairs += (r1 > 3500 ? 1 : 0) + (r2 > 3500 ? 1 : 0);
    const Engagement e = Make(m, {1, 2}, {red, at(r1), at(r2)});
    SafetyShield shield;
    shield.Prepare(e);
    const ThreatCounts got = shield.Threats(e, 0);
    const ThreatCounts want = DepthTwoThreatsByDefinition(e, m);
    for (int i = 0; i < kActionCount; ++i) EXPECT_EQ(got[i], want[i]) << "trial " << trial << " " << ActionName(i);
    threatened += *std::max_element(want.begin(), want.end()) > 0 ? 1 : 0;
  }
  EXPECT_GT(far_pairs, 8);
  EXPECT_GT(threatened, 4);
}

}  // namespace
}  // namespace wingman::sim
