#include "sim/initialisation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace wingman::sim {
namespace {

TEST(Initialisation, RedsAtTheirFixedOffsets) {
  const InitParams init;
  const UavState r0 = RedStart(init, 0);
  EXPECT_EQ(r0.x_m, 0.0);
  EXPECT_EQ(r0.y_m, 0.0);
  EXPECT_EQ(r0.z_m, 7000.0);
  EXPECT_EQ(r0.psi_rad, 0.0);
  EXPECT_EQ(r0.gamma_rad, 0.0);
  EXPECT_EQ(r0.v_mps, 200.0);
  EXPECT_EQ(RedStart(init, 1).x_m, 1000.0);
  EXPECT_EQ(RedStart(init, 2).x_m, -1000.0);
  EXPECT_EQ(RedStart(init, 3).x_m, 2000.0);
  EXPECT_EQ(RedStart(init, 4).x_m, -2000.0);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(RedStart(init, i).z_m, 7000.0);
    EXPECT_EQ(RedStart(init, i).y_m, 0.0);
  }
}

TEST(Initialisation, BluesUniformInTheBoxOutsideTheVacuumZone) {
  const InitParams init;
  Rng rng(123);
  const int kDraws = 20000;
  double sum_x = 0, sum_y = 0, sum_z = 0, sum_psi = 0;
  int near_edge = 0, corner_quadrant = 0;
  for (int k = 0; k < kDraws; ++k) {
    const UavState s = DrawBlueStart(init, {RedStart(init, 0)}, rng);
    ASSERT_LE(std::abs(s.x_m), 10000.0);
    ASSERT_LE(std::abs(s.y_m), 10000.0);
    ASSERT_GE(s.z_m, 4000.0);
    ASSERT_LE(s.z_m, 10000.0);
    ASSERT_FALSE(std::abs(s.x_m) < 2000.0 && std::abs(s.y_m) < 2000.0) << s.x_m << " " << s.y_m;
    ASSERT_FALSE(InVacuumZone(init, s));
    ASSERT_EQ(s.gamma_rad, 0.0);
    ASSERT_EQ(s.v_mps, 200.0);
    ASSERT_GE(s.psi_rad, -std::numbers::pi);
    ASSERT_LT(s.psi_rad, std::numbers::pi);
    sum_x += s.x_m;
    sum_y += s.y_m;
    sum_z += s.z_m;
    sum_psi += s.psi_rad;
    near_edge += std::abs(s.x_m) > 9000.0 ? 1 : 0;
    corner_quadrant += (s.x_m > 0 && s.y_m > 0) ? 1 : 0;
  }
  // centred: means within ~4 standard errors
  EXPECT_NEAR(sum_x / kDraws, 0.0, 4 * 5800.0 / std::sqrt(kDraws));
  EXPECT_NEAR(sum_y / kDraws, 0.0, 4 * 5800.0 / std::sqrt(kDraws));
  EXPECT_NEAR(sum_z / kDraws, 7000.0, 4 * 1732.0 / std::sqrt(kDraws));
  EXPECT_NEAR(sum_psi / kDraws, 0.0, 4 * 1.81 / std::sqrt(kDraws));
  // uniform over the allowed area (400 - 16 = 384 units of 1 km^2): |x| > 9 km has 2*20*1 = 40
  EXPECT_NEAR(static_cast<double>(near_edge) / kDraws, 40.0 / 384.0, 0.01);
  EXPECT_NEAR(static_cast<double>(corner_quadrant) / kDraws, 0.25, 0.015);
}

TEST(Initialisation, SameSeedSameStarts) {
  const InitParams init;
  const Scenario s{3, 2};
  Rng a(9), b(9), c(10);
  const auto x = InitialStates(init, s, a);
  const auto y = InitialStates(init, s, b);
  const auto z = InitialStates(init, s, c);
  ASSERT_EQ(x.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(x[i].x_m, y[i].x_m);
    EXPECT_EQ(x[i].psi_rad, y[i].psi_rad);
  }
  EXPECT_NE(x[3].x_m, z[3].x_m);
}

TEST(Initialisation, BluesKeepTheirSeparation) {
  InitParams init;
  init.min_separation_m = 3000.0;
  Rng rng(5);
  const auto states = InitialStates(init, Scenario{1, 6}, rng);
  for (std::size_t a = 0; a < states.size(); ++a)
    for (std::size_t b = a + 1; b < states.size(); ++b)
      EXPECT_GE(std::hypot(states[a].x_m - states[b].x_m, states[a].y_m - states[b].y_m, states[a].z_m - states[b].z_m),
                3000.0);
}

TEST(Initialisation, ImpossibleBoxIsAClearError) {
  InitParams init;
  init.vacuum_x_m = init.box_x_m;
  init.vacuum_y_m = init.box_y_m;
  Rng rng(1);
  EXPECT_THROW(DrawBlueStart(init, {}, rng), std::runtime_error);
}

}  // namespace
}  // namespace wingman::sim
