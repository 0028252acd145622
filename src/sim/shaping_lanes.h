// Internal to the SIMD kernels (sim/rollout_kernels.h): the matrix game's pursuit shaping
// of one own action against every opponent action, the opponent's actions as lanes, in
// MatrixGame::Payoff's order of operations (PursuitShapingRow's scalar reference).
#pragma once

#include <cmath>
#include <numbers>

#include "sim/rollout_lanes.h"

namespace wingman::sim::rollout_lanes {

/// The shaping row over L::kWidth lanes; `L` as Lanes takes it, plus StoreUnaligned, Sqrt (IEEE, as
/// std::sqrt), Abs, Acos and Exp (libmvec), and IfPositive(a, then, otherwise).
template <typename L>
struct ShapingLanes {
  using V = typename L::V;
  static constexpr int kWidth = L::kWidth;

  static V Apply(V a, bool libm, double (*f)(double), V (*vector_f)(V)) {
    if (!libm) return vector_f(a);
    alignas(64) double lanes[kWidth];
    L::Store(lanes, a);
    for (double& x : lanes) x = f(x);
    return L::Load(lanes);
  }
  static double LibmAcos(double x) { return std::acos(x); }
  static double LibmExp(double x) { return std::exp(x); }

  static void Row(const EndLanes& own, int i, const EndLanes& opp, const ShapingWeights& w, bool libm_trig,
                  double* out) {
    const V ax = L::Set1(own.x[i]), ay = L::Set1(own.y[i]), az = L::Set1(own.z[i]);
    const V odx = L::Set1(own.dir_x[i]), ody = L::Set1(own.dir_y[i]), odz = L::Set1(own.dir_z[i]);
    const V ovx = L::Set1(own.vel_x[i]), ovy = L::Set1(own.vel_y[i]), ovz = L::Set1(own.vel_z[i]);
    const V zero = L::Set1(0.0), one = L::Set1(1.0), minus_one = L::Set1(-1.0),
            half_pi = L::Set1(std::numbers::pi / 2.0);
    const V two_pi = L::Set1(2.0 * std::numbers::pi), d_opt = L::Set1(w.d_opt_m), d0 = L::Set1(w.d0_m);
    const V v_max = L::Set1(w.speed_max_mps);
    const V w_angle = L::Set1(w.w_angle), w_distance = L::Set1(w.w_distance), w_velocity = L::Set1(w.w_velocity);
    for (int first = 0; first < kLanes; first += kWidth) {
      const V lx = L::Load(opp.x + first) - ax, ly = L::Load(opp.y + first) - ay, lz = L::Load(opp.z + first) - az;
      const V d = L::Sqrt(lx * lx + ly * ly + lz * lz);
      const V pdx = L::Load(opp.dir_x + first), pdy = L::Load(opp.dir_y + first), pdz = L::Load(opp.dir_z + first);
      const V cos_antenna = L::Min(one, L::Max(minus_one, (odx * lx + ody * ly + odz * lz) / d));
      const V cos_aspect = L::Min(one, L::Max(minus_one, (pdx * lx + pdy * ly + pdz * lz) / d));
      const V antenna = L::IfPositive(d, Apply(cos_antenna, libm_trig, LibmAcos, L::Acos), half_pi);
      const V aspect = L::IfPositive(d, Apply(cos_aspect, libm_trig, LibmAcos, L::Acos), half_pi);
      const V closing = L::IfPositive(d, (ovx * lx + ovy * ly + ovz * lz) / d, zero);
      const V r_angle = one - (antenna + aspect) / two_pi;
      const V r_distance = Apply(-L::Abs(d - d_opt) / d0, libm_trig, LibmExp, L::Exp);
      const V r_velocity = closing / v_max;
      L::StoreUnaligned(out + first, w_angle * r_angle + w_distance * r_distance + w_velocity * r_velocity);
    }
  }
};

}  // namespace wingman::sim::rollout_lanes
