#include "sim/observation.h"

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "sim/rng.h"
#include "test_support.h"

namespace wingman::sim {
namespace {

using testing::Deg;
using testing::kPi;
using testing::Level;

TEST(Observation, ThirteenNumbersInTheDocumentedOrderAndScales) {
  const Model model;
  const UavState u = Level(0, 0, 7000, 0.0, 200.0);
  UavState t = Level(0, 10000, 13000, kPi / 2, 300.0);
  t.gamma_rad = Deg(45);
  const Observation o = Observe(u, t, model);
  EXPECT_EQ(o.size(), 13u);
  EXPECT_FLOAT_EQ(o[0], 0.0f);  // z_U at mid-airspace
  EXPECT_FLOAT_EQ(o[1], 0.0f);  // v_U at mid-speed
  EXPECT_FLOAT_EQ(o[2], 0.0f);  // gamma_U
  EXPECT_FLOAT_EQ(o[3], 0.0f);  // psi_U
  EXPECT_FLOAT_EQ(o[4], 1.0f);  // z_T at the ceiling
  EXPECT_FLOAT_EQ(o[5], 1.0f);  // v_T at the top speed
  EXPECT_FLOAT_EQ(o[6], 0.5f);  // gamma_T = 45 deg
  EXPECT_FLOAT_EQ(o[7], 0.5f);  // psi_T = 90 deg
  const double d = std::hypot(10000.0, 6000.0);
  const double elevation = std::atan2(6000.0, 10000.0);
  EXPECT_NEAR(o[8], elevation / (kPi / 2) - 1.0, 1e-6);  // alpha_U
  EXPECT_NEAR(o[10], d / 10000.0 - 1.0, 1e-6);
  EXPECT_NEAR(o[11], elevation / (kPi / 2), 1e-6);  // gamma_P
  EXPECT_NEAR(o[12], 0.0, 1e-6);                    // psi_P: due north
}

TEST(Observation, EveryEntryStaysInRangeOverTheEnvelope) {
  const Model model;
  Rng rng(77);
  for (int k = 0; k < 20000; ++k) {
    auto draw = [&] {
      UavState s;
      s.x_m = rng.Uniform(-30000, 30000);
      s.y_m = rng.Uniform(-30000, 30000);
      s.z_m = rng.Uniform(1000, 13000);
      s.v_mps = rng.Uniform(100, 300);
      s.gamma_rad = rng.Uniform(-Deg(80), Deg(80));
      s.psi_rad = rng.Uniform(-kPi, kPi);
      return s;
    };
    const Observation o = Observe(draw(), draw(), model);
    for (int i = 0; i < kObservationSize; ++i) {
      ASSERT_GE(o[i], -1.0f) << "entry " << i;
      ASSERT_LE(o[i], i == 10 ? 3.0f : 1.0f) << "entry " << i;
    }
  }
}

TEST(Observation, DistanceIsClippedFarAway) {
  const Model model;
  const Observation o = Observe(Level(0, 0, 7000, 0), Level(0, 90000, 7000, 0), model);
  EXPECT_FLOAT_EQ(o[10], 3.0f);
}

// 2v2 from given starts: red0 at the origin heading north, red1 3 km east of it,
// blue0 (id 2) 8 km north, blue1 (id 3) 5 km west heading east (its nose on red0).
Engagement TwoOnTwo(const Model& model) {
  std::vector<UavState> starts = {Level(0, 0, 7000, 0.0), Level(3000, 0, 7000, 0.0), Level(0, 8000, 7000, kPi),
                                  Level(-5000, 0, 7000, kPi / 2)};
  return Engagement(model, Scenario{2, 2}, 300.0, std::move(starts));
}

std::vector<float> Observed(const Engagement& e, int id, int target, ObservationPreset preset) {
  std::vector<float> out(ObservationSize(preset), -9.0f);
  ObserveInto(e, id, target, preset, out);
  return out;
}

TEST(Observation, PresetsByNameAndWidth) {
  EXPECT_EQ(ObservationSize(ObservationPreset::kPaper), 13);
  EXPECT_EQ(ObservationSize(ObservationPreset::kExtended), 33);
  EXPECT_EQ(ParseObservationPreset("extended"), ObservationPreset::kExtended);
  EXPECT_STREQ(ObservationPresetName(ParseObservationPreset("paper")), "paper");
  EXPECT_THROW(ParseObservationPreset("full"), std::invalid_argument);
  EXPECT_EQ(PresetOfSize(33), ObservationPreset::kExtended);
  EXPECT_EQ(PresetOfSize(13), ObservationPreset::kPaper);
  EXPECT_EQ(ObservationSize(ObservationPreset::kProximity), 37);
  EXPECT_EQ(PresetOfSize(37), ObservationPreset::kProximity);
  EXPECT_STREQ(ObservationPresetName(ParseObservationPreset("proximity")), "proximity");
  EXPECT_FALSE(PresetOfSize(14).has_value());
}

TEST(Observation, ProximityIsTheExtendedRowThenCloseRangeDistanceAndClosingSpeed) {
  const Model model;
  const Engagement e = TwoOnTwo(model);
  const std::vector<float> extended = Observed(e, 0, 2, ObservationPreset::kExtended);
  const std::vector<float> o = Observed(e, 0, 2, ObservationPreset::kProximity);
  ASSERT_EQ(o.size(), 37u);
  EXPECT_TRUE(std::equal(extended.begin(), extended.end(), o.begin()));
  const std::array<float, 2> threat = ObserveProximity(e.uav(0).state, e.uav(3).state, model);
  const std::array<float, 2> mate = ObserveProximity(e.uav(0).state, e.uav(1).state, model);
  EXPECT_EQ(o[33], threat[0]);
  EXPECT_EQ(o[34], threat[1]);
  EXPECT_EQ(o[35], mate[0]);
  EXPECT_EQ(o[36], mate[1]);
}

TEST(Observation, ProximityResolvesCloseRangeAndTheClosingSpeed) {
  const Model model;  // speed_max 300 m/s
  // 500 m apart, head on at 200 m/s each: closing at 400 m/s
  const UavState u = Level(0, 0, 7000, 0.0), head_on = Level(0, 500, 7000, kPi);
  std::array<float, 2> p = ObserveProximity(u, head_on, model);
  EXPECT_NEAR(p[0], 2.0 * 500.0 / 2000.0 - 1.0, 1e-6);
  EXPECT_NEAR(p[1], 400.0 / 600.0, 1e-6);
  // flying apart side by side at the same speed: no closing; beyond the range: 1
  p = ObserveProximity(u, Level(3000, 0, 7000, 0.0), model);
  EXPECT_EQ(p[0], 1.0f);
  EXPECT_NEAR(p[1], 0.0, 1e-6);
  // ahead and flying away faster: opening, a negative closing speed
  UavState away = Level(0, 100, 7000, 0.0);
  away.v_mps = 260.0;
  p = ObserveProximity(u, away, model);
  EXPECT_NEAR(p[0], 2.0 * 100.0 / 2000.0 - 1.0, 1e-6);
  EXPECT_NEAR(p[1], -60.0 / 600.0, 1e-6);
}

TEST(Observation, ThePaperPresetIsObserveUnchanged) {
  const Model model;
  const Engagement e = TwoOnTwo(model);
  const Observation paper = Observe(e.uav(0).state, e.uav(2).state, model);
  EXPECT_EQ(Observed(e, 0, 2, ObservationPreset::kPaper), std::vector<float>(paper.begin(), paper.end()));
}

TEST(Observation, ExtendedAddsTheOtherOpponentAndTheNearestTeammate) {
  const Model model;
  const Engagement e = TwoOnTwo(model);
  const std::vector<float> o = Observed(e, 0, 2, ObservationPreset::kExtended);
  const Observation to_target = Observe(e.uav(0).state, e.uav(2).state, model);
  const Observation to_threat = Observe(e.uav(0).state, e.uav(3).state, model);
  const Observation to_mate = Observe(e.uav(0).state, e.uav(1).state, model);
  EXPECT_TRUE(std::equal(to_target.begin(), to_target.end(), o.begin()));
  // each block: present, then the paper's last nine numbers for that UAV
  EXPECT_EQ(o[13], 1.0f);
  EXPECT_TRUE(std::equal(to_threat.begin() + 4, to_threat.end(), o.begin() + 14));
  EXPECT_EQ(o[23], 1.0f);
  EXPECT_TRUE(std::equal(to_mate.begin() + 4, to_mate.end(), o.begin() + 24));
  std::vector<float> short_row(13);
  EXPECT_THROW(ObserveInto(e, 0, 2, ObservationPreset::kExtended, short_row), std::invalid_argument);
}

TEST(Observation, ExtendedBlocksAreZeroWithoutSuchAUav) {
  const Model model;
  const Engagement duel(model, Scenario{1, 1}, 300.0,
                        std::vector<UavState>{Level(0, 0, 7000, 0.0), Level(0, 8000, 7000, kPi)});
  const std::vector<float> o = Observed(duel, 0, 1, ObservationPreset::kExtended);
  const Observation paper = Observe(duel.uav(0).state, duel.uav(1).state, model);
  EXPECT_TRUE(std::equal(paper.begin(), paper.end(), o.begin()));
  EXPECT_TRUE(std::all_of(o.begin() + 13, o.end(), [](float x) { return x == 0.0f; }));
  const std::vector<float> near = Observed(duel, 0, 1, ObservationPreset::kProximity);
  EXPECT_TRUE(std::all_of(near.begin() + 13, near.end(), [](float x) { return x == 0.0f; }));
}

TEST(Observation, TheThreatIsTheOpponentWhoseNoseIsOnThisUav) {
  const Model model;
  // 3v3, red0 at the origin: besides its target (blue 3, 9 km north, nose on), blue 4
  // is nearer (4 km) but flies away from red0; blue 5 is 6 km off with its nose on it
  std::vector<UavState> starts = {Level(0, 0, 7000, 0.0),        Level(0, -9000, 7000, 0.0),
                                  Level(20000, 0, 7000, 0.0),    Level(0, 9000, 7000, kPi),
                                  Level(4000, 0, 7000, kPi / 2), Level(-6000, 0, 7000, kPi / 2)};
  const Engagement e(model, Scenario{3, 3}, 300.0, std::move(starts));
  EXPECT_EQ(MostThreateningOther(e, 0, 3), 5);  // 6 km x 1 against 4 km x 3
  // the target is never the threat: with 5 the target, blue 3 (9 km, nose on) beats blue 4
  EXPECT_EQ(MostThreateningOther(e, 0, 5), 3);
  EXPECT_EQ(NearestTeammate(e, 0), 1);
  EXPECT_EQ(NearestTeammate(e, 2), 0);
}

}  // namespace
}  // namespace wingman::sim
