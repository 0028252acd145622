#include "sim/rollout_kernels.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>
#include <vector>

#include "sim/actions.h"
#include "sim/dynamics.h"
#include "sim/engagement.h"
#include "sim/matrix_game.h"
#include "sim/rng.h"
#include "sim/shield.h"
#include "test_support.h"

namespace wingman::sim {
namespace {

using testing::kPi;

std::vector<SimdKernel> SimdKernelsHere() {
  std::vector<SimdKernel> kernels;
  for (SimdKernel k : {SimdKernel::kAvx2, SimdKernel::kAvx512})
    if (SimdKernelSupported(k)) kernels.push_back(k);
  return kernels;
}

// Random starts over the whole envelope: at and beyond the speed and pitch clamps,
// headings by the wrap at +-pi, hard pulls and rolls (the actions do the rest).
UavState RandomStart(Rng& rng) {
  UavState s;
  s.x_m = rng.Uniform(-40000, 40000);
  s.y_m = rng.Uniform(-40000, 40000);
  s.z_m = rng.Uniform(800, 13200);
  s.v_mps = rng.Uniform(95, 305);
  s.gamma_rad = rng.Uniform(-1.45, 1.45);
  s.psi_rad = rng.UniformInt(4) == 0 ? kPi - rng.Uniform(0, 0.05) : rng.Uniform(-kPi, kPi);
  return s;
}

// The states, then for each its velocity as the kernel gives it and as Velocity computes it.
struct Flown {
  std::vector<UavState> states;
  std::vector<Vec3> velocities, velocities_of_states;
};

Flown Rollout(const UavState& start, SimdKernel kernel, Trig trig, const FlightParams& f = {}) {
  const int substeps = SubstepsPerDecision(f);
  Flown flown;
  flown.states.resize(static_cast<std::size_t>(kActionCount) * substeps);
  std::vector<SubstepLanes> lanes(substeps);
  double cos_pitch[kLanes];
  RolloutActions(start, f, substeps, f.decision_period_s / substeps, flown.states, lanes, cos_pitch, kernel, trig);
  for (int a = 0; a < kActionCount; ++a) {
    for (int k = 0; k < substeps; ++k) {
      const UavState& s = flown.states[a * substeps + k];
      const SubstepLanes& l = lanes[k];
      // the lanes hold the states' own positions and speeds
      EXPECT_TRUE(l.x[a] == s.x_m && l.y[a] == s.y_m && l.z[a] == s.z_m && l.v[a] == s.v_mps) << a << " " << k;
      flown.velocities.push_back({l.vel_x[a], l.vel_y[a], l.vel_z[a]});
      flown.velocities_of_states.push_back(Velocity(s));
    }
    const double end_pitch = flown.states[a * substeps + substeps - 1].gamma_rad;
    if (trig == Trig::kLibm || kernel == SimdKernel::kScalar)
      EXPECT_EQ(cos_pitch[a], std::cos(end_pitch)) << a;
    else
      EXPECT_NEAR(cos_pitch[a], std::cos(end_pitch), 1e-15) << a;
  }
  return flown;
}

bool SameBits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

// The reference written out: Rk4Step, action by action, as the engagement flies.
std::vector<UavState> Reference(const UavState& start, const FlightParams& f = {}) {
  const int substeps = SubstepsPerDecision(f);
  std::vector<UavState> out;
  for (int a = 0; a < kActionCount; ++a) {
    UavState s = start;
    for (int k = 0; k < substeps; ++k) {
      Rk4Step(s, Hold(ActionControls(a)), f.decision_period_s / substeps, f);
      out.push_back(s);
    }
  }
  return out;
}

TEST(RolloutKernels, TheScalarKernelIsRk4StepActionByAction) {
  Rng rng(32);
  for (int trial = 0; trial < 50; ++trial) {
    const UavState start = RandomStart(rng);
    const Flown got = Rollout(start, SimdKernel::kScalar, Trig::kVector);
    const std::vector<UavState> want = Reference(start);
    ASSERT_EQ(std::memcmp(got.states.data(), want.data(), want.size() * sizeof(UavState)), 0) << "trial " << trial;
    ASSERT_TRUE(SameBits(got.velocities, got.velocities_of_states)) << "trial " << trial;
  }
}

TEST(RolloutKernels, EverySimdKernelWithScalarTrigIsTheReferenceToTheBitVelocitiesIncluded) {
  if (SimdKernelsHere().empty()) GTEST_SKIP() << "no SIMD kernel on this CPU";
  Rng rng(2411);
  FlightParams coarse;
  coarse.substep_s = 0.25;  // another step count and step size
  for (SimdKernel kernel : SimdKernelsHere()) {
    for (int trial = 0; trial < 300; ++trial) {
      const UavState start = RandomStart(rng);
      const FlightParams& f = trial % 3 == 0 ? coarse : FlightParams{};
      const Flown got = Rollout(start, kernel, Trig::kLibm, f);
      const std::vector<UavState> want = Reference(start, f);
      ASSERT_EQ(got.states.size(), want.size());
      ASSERT_EQ(std::memcmp(got.states.data(), want.data(), want.size() * sizeof(UavState)), 0)
          << SimdKernelName(kernel) << " trial " << trial;
      ASSERT_TRUE(SameBits(got.velocities, got.velocities_of_states)) << SimdKernelName(kernel) << " trial " << trial;
    }
  }
}

// libmvec's sin and cos are within 4 ulp of glibc's: over one decision period the
// rollouts stay within 1e-9 of the reference, relative to each quantity's scale.
TEST(RolloutKernels, EverySimdKernelWithVectorTrigIsWithinTheStatedTolerance) {
  if (SimdKernelsHere().empty()) GTEST_SKIP() << "no SIMD kernel on this CPU";
  Rng rng(7);
  for (SimdKernel kernel : SimdKernelsHere()) {
    int differing = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const UavState start = RandomStart(rng);
      const Flown flown = Rollout(start, kernel, Trig::kVector);
      const std::vector<UavState> want = Reference(start);
      for (std::size_t n = 0; n < want.size(); ++n) {
        const UavState& g = flown.states[n];
        const UavState& w = want[n];
        const Vec3 &gv = flown.velocities[n], wv = Velocity(w);
        ASSERT_NEAR(gv.x, wv.x, 1e-9 * 300);
        ASSERT_NEAR(gv.y, wv.y, 1e-9 * 300);
        ASSERT_NEAR(gv.z, wv.z, 1e-9 * 300);
        ASSERT_NEAR(g.x_m, w.x_m, 1e-9 * 4e4) << SimdKernelName(kernel) << " trial " << trial;
        ASSERT_NEAR(g.y_m, w.y_m, 1e-9 * 4e4);
        ASSERT_NEAR(g.z_m, w.z_m, 1e-9 * 1.3e4);
        ASSERT_NEAR(g.v_mps, w.v_mps, 1e-9 * 300);
        ASSERT_NEAR(g.gamma_rad, w.gamma_rad, 1e-9);
        // the heading wraps: compare on the circle
        ASSERT_NEAR(std::remainder(g.psi_rad - w.psi_rad, 2 * kPi), 0.0, 1e-9);
        differing += std::memcmp(&g, &w, sizeof g) != 0 ? 1 : 0;
      }
    }
    EXPECT_GT(differing, 0) << "libmvec gave glibc's bits everywhere: the test no longer tells the kernels apart";
  }
}

// Two UAVs' rollouts a few km apart, as the matrix game scores them.
std::pair<ActionRollouts, ActionRollouts> RolloutPair(Rng& rng, const Model& model) {
  UavState own = RandomStart(rng), opp = RandomStart(rng);
  opp.x_m = own.x_m + rng.Uniform(-6000, 6000);
  opp.y_m = own.y_m + rng.Uniform(-6000, 6000);
  if (rng.UniformInt(10) == 0) opp = own;  // d = 0 for some pairs: the terms' defaults
  std::pair<ActionRollouts, ActionRollouts> pair;
  pair.first.Compute(own, model, SimdKernel::kScalar);
  pair.second.Compute(opp, model, SimdKernel::kScalar);
  return pair;
}

TEST(RolloutKernels, EveryShapingRowWithScalarMathIsTheReferenceToTheBit) {
  if (SimdKernelsHere().empty()) GTEST_SKIP() << "no SIMD kernel on this CPU";
  const Model model;
  const ShapingWeights w{0.4, 0.3, 0.3, 400.0, 2000.0, 300.0};
  Rng rng(99);
  for (int trial = 0; trial < 100; ++trial) {
    const auto [own, opp] = RolloutPair(rng, model);
    for (int i = 0; i < kActionCount; ++i) {
      double want[kLanes];
      for (int j = 0; j < kLanes; ++j) want[j] = PursuitShapingPayoff(own.ends(), i, opp.ends(), j, w);
      for (SimdKernel kernel : SimdKernelsHere()) {
        double exact[kLanes], vector[kLanes];
        PursuitShapingRow(own.ends(), i, opp.ends(), w, exact, kernel, Trig::kLibm);
        PursuitShapingRow(own.ends(), i, opp.ends(), w, vector, kernel, Trig::kVector);
        for (int j = 0; j < kActionCount; ++j) {
          ASSERT_EQ(std::memcmp(&exact[j], &want[j], sizeof(double)), 0)
              << SimdKernelName(kernel) << " trial " << trial << " i " << i << " j " << j;
          ASSERT_NEAR(vector[j], want[j], 1e-12) << SimdKernelName(kernel) << " trial " << trial;
        }
      }
    }
  }
}

// Close pairs of every kind: tail chases in range either way round, head-on
// collisions, passes, and far pairs, in the plain and the full game, with interceptions
// judged at every substep or at the decision instants only.
TEST(RolloutKernels, EveryEventRowAndColumnIsFirstEventToTheBit) {
  if (SimdKernelsHere().empty()) GTEST_SKIP() << "no SIMD kernel on this CPU";
  Rng rng(3201);
  int counted[5] = {};
  for (int trial = 0; trial < 400; ++trial) {
    Model model;
    model.matrix_game.plain = trial % 5 == 4;
    model.interception.at_decisions_only = trial % 3 == 2;
    const MatrixGame game(model);
    UavState own = RandomStart(rng), opp = own;
    const double gap = rng.Uniform(50, 1500), bearing = rng.Uniform(-kPi, kPi);
    opp.x_m += gap * std::sin(bearing);
    opp.y_m += gap * std::cos(bearing);
    opp.z_m += rng.Uniform(-200, 200);
    opp.psi_rad = trial % 2 == 0 ? own.psi_rad : WrapPi(own.psi_rad + kPi + rng.Uniform(-0.5, 0.5));
    opp.v_mps = rng.Uniform(120, 290);
    ActionRollouts a, b;
    a.Compute(own, model, SimdKernel::kScalar);
    b.Compute(opp, model, SimdKernel::kScalar);
    for (bool interceptions : {true, false}) {
      for (int i = 0; i < kActionCount; ++i) {
        for (SimdKernel kernel : SimdKernelsHere()) {
          EventRules rules{!model.matrix_game.plain,
                           interceptions,
                           model.interception.at_decisions_only,
                           model.airspace.collision_distance_m * model.airspace.collision_distance_m,
                           model.matrix_game.collision_horizon_s,
                           InterceptionTest(model.interception).range_sq_m2,
                           InterceptionTest(model.interception).cos_antenna_train_max,
                           InterceptionTest(model.interception).cos_aspect_max};
          LaneEvent row[kLanes], column[kLanes];
          FirstEventRow(a.start(), a.lanes(), i, b.start(), b.lanes(), rules, row, kernel);
          // the column: every own action as a lane against opponent action i
          FirstEventColumn(a.start(), a.lanes(), b.start(), b.lanes(), i, rules, column, kernel);
          static constexpr PeriodEvent kByLane[] = {PeriodEvent::kNone, PeriodEvent::kCollision,
                                                    PeriodEvent::kIntercepts, PeriodEvent::kIntercepted};
          for (int j = 0; j < kActionCount; ++j) {
            const PeriodEvent want = game.FirstEvent(a, i, b, j, interceptions);
            if (want != PeriodEvent::kOwnExit) {  // the row leaves the airspace to its caller
              ASSERT_EQ(kByLane[row[j]], want)
                  << SimdKernelName(kernel) << " row, trial " << trial << " i " << i << " j " << j;
              ++counted[static_cast<int>(want)];
            }
            const PeriodEvent want_column = game.FirstEvent(a, j, b, i, interceptions);
            if (want_column != PeriodEvent::kOwnExit) {
              ASSERT_EQ(kByLane[column[j]], want_column)
                  << SimdKernelName(kernel) << " column, trial " << trial << " own " << j << " opp " << i;
            }
          }
        }
      }
    }
  }
  // every event was met
  for (PeriodEvent e :
       {PeriodEvent::kNone, PeriodEvent::kCollision, PeriodEvent::kIntercepts, PeriodEvent::kIntercepted})
    EXPECT_GT(counted[static_cast<int>(e)], 100) << static_cast<int>(e);
}

TEST(RolloutKernels, EveryInterceptsLanesIsTheInterceptionTestToTheBit) {
  if (SimdKernelsHere().empty()) GTEST_SKIP() << "no SIMD kernel on this CPU";
  Rng rng(505);
  const Model model;
  InterceptionParams wide = model.interception;
  wide.range_m = 3000.0;
  wide.antenna_train_max_rad = 0.6;
  const InterceptionTest test(wide);
  int hits = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const UavState target = RandomStart(rng);
    UavState chaser = target;
    chaser.x_m -= rng.Uniform(-2500, 2500);
    chaser.y_m -= rng.Uniform(-500, 3000) * std::cos(target.psi_rad);
    ActionRollouts u, t;
    u.Compute(chaser, model, SimdKernel::kScalar);
    t.Compute(target, model, SimdKernel::kScalar);
    const int at = static_cast<int>(rng.UniformInt(kActionCount));
    unsigned want = 0;
    for (int j = 0; j < kActionCount; ++j)
      want |= test(u.End(j), u.EndVelocity(j), t.End(at), t.EndVelocity(at)) ? 1u << j : 0u;
    unsigned want_targets = 0;  // the other way round: action `at` of t intercepting each of u's
    for (int j = 0; j < kActionCount; ++j)
      want_targets |= test(t.End(at), t.EndVelocity(at), u.End(j), u.EndVelocity(j)) ? 1u << j : 0u;
    for (SimdKernel kernel : SimdKernelsHere()) {
      ASSERT_EQ(InterceptsLanes(u.lanes().back(), t.lanes().back(), at, true, test.range_sq_m2,
                                test.cos_antenna_train_max, test.cos_aspect_max, kernel),
                want)
          << SimdKernelName(kernel) << " trial " << trial;
      ASSERT_EQ(InterceptsLanes(u.lanes().back(), t.lanes().back(), at, false, test.range_sq_m2,
                                test.cos_antenna_train_max, test.cos_aspect_max, kernel),
                want_targets)
          << SimdKernelName(kernel) << " trial " << trial;
    }
    hits += std::popcount(want);
  }
  EXPECT_GT(hits, 100);
}

// What the rollouts decide: the matrix game's choice and the shield's, on random close
// 2v2 states, are the same with every kernel as with the scalar reference.
TEST(RolloutKernels, TheMatrixGameAndTheShieldDecideAsWithTheScalarReference) {
  if (SimdKernelsHere().empty()) GTEST_SKIP() << "no SIMD kernel on this CPU";
  const SimdKernel before = ActiveRolloutKernel();
  Rng rng(515);
  int compared = 0;
  for (int trial = 0; trial < 120; ++trial) {
    Model m;
    m.shield.depth = 1 + trial % 2;
    const auto near = [&](double x, double y, double z) {
      UavState s = testing::Level(x + rng.Uniform(-1500, 1500), y + rng.Uniform(-1500, 1500), z, rng.Uniform(-kPi, kPi),
                                  rng.Uniform(120, 290));
      s.gamma_rad = rng.Uniform(-0.6, 0.6);
      return s;
    };
    const double z = rng.Uniform(1600, 12400);
    const Engagement e(m, Scenario{2, 2}, 300.0, {near(0, 0, z), near(0, 600, z), near(900, 0, z), near(0, -900, z)});
    std::vector<float> preference(kActionCount);
    for (float& p : preference) p = static_cast<float>(rng.Uniform(0, 1));
    std::vector<int> decisions;
    for (SimdKernel kernel : [&] {
           std::vector<SimdKernel> all = SimdKernelsHere();
           all.insert(all.begin(), SimdKernel::kScalar);
           return all;
         }()) {
      SetActiveRolloutKernel(kernel);
      MatrixGamePolicy matrix;
      SafetyShield shield;
      shield.Prepare(e);
      const int red = shield.Decide(e, 0, preference), blue = matrix.ChooseAction(e, 2);
      if (kernel == SimdKernel::kScalar) {
        decisions = {red, blue};
      } else {
        EXPECT_EQ(red, decisions[0]) << SimdKernelName(kernel) << " shield, trial " << trial;
        EXPECT_EQ(blue, decisions[1]) << SimdKernelName(kernel) << " matrix game, trial " << trial;
        ++compared;
      }
    }
  }
  SetActiveRolloutKernel(before);
  EXPECT_GE(compared, 120);
}

TEST(RolloutKernels, KernelNamesParseAndABadOneSaysWhatWasExpected) {
  EXPECT_EQ(ParseSimdKernel("scalar"), SimdKernel::kScalar);
  EXPECT_EQ(ParseSimdKernel("best"), SimdKernel::kBest);
  EXPECT_EQ(ResolveSimdKernel(SimdKernel::kScalar), SimdKernel::kScalar);
  EXPECT_NE(ResolveSimdKernel(SimdKernel::kBest), SimdKernel::kBest);
  for (SimdKernel k : SimdKernelsHere()) EXPECT_EQ(ParseSimdKernel(SimdKernelName(k)), k);
  try {
    ParseSimdKernel("sse9");
    FAIL() << "an unknown kernel parsed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected one of best, scalar, avx2, avx512"), std::string::npos) << e.what();
  }
}

TEST(RolloutKernels, AShortBufferIsRefused) {
  std::vector<UavState> out(10), enough(150);
  std::vector<SubstepLanes> lanes(10), too_few(9);
  double cos_pitch[kLanes];
  EXPECT_THROW(RolloutActions({}, {}, 10, 0.1, out, lanes, cos_pitch, SimdKernel::kScalar), std::invalid_argument);
  EXPECT_THROW(RolloutActions({}, {}, 10, 0.1, enough, too_few, cos_pitch, SimdKernel::kScalar), std::invalid_argument);
  LaneEvent events[kLanes];
  EXPECT_THROW(FirstEventRow({}, lanes, 0, {}, lanes, {}, events, SimdKernel::kScalar), std::invalid_argument);
  for (SimdKernel kernel : SimdKernelsHere()) {
    EXPECT_THROW(FirstEventRow({}, lanes, 0, {}, lanes, {}, std::span<LaneEvent>(events, 15), kernel),
                 std::invalid_argument);
    EXPECT_THROW(FirstEventColumn({}, lanes, {}, too_few, 0, {}, events, kernel), std::invalid_argument);
  }
}

}  // namespace
}  // namespace wingman::sim
