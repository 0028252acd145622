// Internal to the rollout kernels (sim/rollout_kernels.h): the lanes' RK4, written once
// over a vector type and instantiated by one translation unit per instruction set, each
// compiled for that set alone. Its instantiations have internal linkage (the traits live
// in anonymous namespaces), and it uses nothing inline from the headers it includes
// (plain structs, <cmath>'s C functions), so nothing that other translation units share
// is ever emitted here with the wider instructions: keep it so.
#pragma once

#include <cmath>
#include <numbers>

#include "sim/lanes.h"
#include "sim/types.h"

namespace wingman::sim {
double WrapPi(double angle_rad);  // sim/dynamics.h, defined with the base instructions
}

namespace wingman::sim::rollout_lanes {

/// The held controls of every action, by lane (sim/dynamics.h's HeldControls).
struct HeldLanes {
  alignas(64) double nx[kLanes];
  alignas(64) double nz_cos_phi[kLanes];
  alignas(64) double nz_sin_phi[kLanes];
};

/// What Rk4Step reads of FlightParams.
struct Envelope {
  double gravity_mps2, speed_min_mps, speed_max_mps, pitch_limit_rad;
};

using Kernel = void (*)(const UavState& start, const HeldLanes& held, const Envelope& envelope, int substeps,
                        double dt_s, bool libm_trig, UavState* out, SubstepLanes* lanes, double* end_cos_pitch);
using ShapingKernel = void (*)(const EndLanes& own, int i, const EndLanes& opp, const ShapingWeights& weights,
                               bool libm_trig, double* out);
using EventRowKernel = void (*)(const UavState& own_start, const SubstepLanes* own, int i, const UavState& opp_start,
                                const SubstepLanes* opp, int substeps, const EventRules& rules, unsigned char* events);
using EventColumnKernel = void (*)(const UavState& own_start, const SubstepLanes* own, const UavState& opp_start,
                                   const SubstepLanes* opp, int j, int substeps, const EventRules& rules,
                                   unsigned char* events);
using InterceptsLanesKernel = unsigned (*)(const SubstepLanes& lanes, const SubstepLanes& single, int index,
                                           bool lanes_intercept, double range_sq_m2, double cos_antenna_train_max,
                                           double cos_aspect_max);

/// One instruction set's kernels (sim/kernel_table.h fills it from the lanes' templates).
struct KernelTable {
  Kernel rollout;
  ShapingKernel shaping_row;
  EventRowKernel event_row;
  EventColumnKernel event_column;
  InterceptsLanesKernel intercepts;
};
const KernelTable& Avx2Kernels();    // rollout_kernels_avx2.cc
const KernelTable& Avx512Kernels();  // rollout_kernels_avx512.cc

// The lanes' state and its rate, component by component (Rk4Step's UavState and StateRate).
template <typename V>
struct LaneState {
  V x, y, z, v, gamma, psi;
};

/// Rk4Step over L::kWidth lanes, in Rk4Step's order of operations. `L` supplies the
/// vector type V (with + - * / as GCC's vector extensions define them), Set1, Load,
/// Store (aligned), StoreUnaligned, Min and Max (as minpd and maxpd: the second operand where either is NaN),
/// and Sin and Cos (libmvec).
template <typename L>
class Lanes {
 public:
  using V = typename L::V;
  static constexpr int kWidth = L::kWidth;

  static void SinCos(V angle, bool libm_trig, V& sin_out, V& cos_out) {
    if (!libm_trig) {
      sin_out = L::Sin(angle);
      cos_out = L::Cos(angle);
      return;
    }
    alignas(64) double a[kWidth], s[kWidth], c[kWidth];
    L::Store(a, angle);
    for (int i = 0; i < kWidth; ++i) {
      s[i] = std::sin(a[i]);
      c[i] = std::cos(a[i]);
    }
    sin_out = L::Load(s);
    cos_out = L::Load(c);
  }

  // sim::Derivative
  static LaneState<V> Derivative(const LaneState<V>& s, V nx, V nz_cos_phi, V nz_sin_phi, V g, bool libm_trig,
                                 V* cos_gamma_out = nullptr) {
    V sin_gamma, cos_gamma, sin_psi, cos_psi;
    SinCos(s.gamma, libm_trig, sin_gamma, cos_gamma);
    if (cos_gamma_out != nullptr) *cos_gamma_out = cos_gamma;
    SinCos(s.psi, libm_trig, sin_psi, cos_psi);
    const V horizontal = s.v * cos_gamma;
    return {horizontal * sin_psi,
            horizontal * cos_psi,
            s.v * sin_gamma,
            g * (nx - sin_gamma),
            g / s.v * (nz_cos_phi - cos_gamma),
            g * nz_sin_phi / horizontal};
  }

  static LaneState<V> Advance(const LaneState<V>& s, const LaneState<V>& r, V dt) {
    return {s.x + dt * r.x, s.y + dt * r.y, s.z + dt * r.z, s.v + dt * r.v, s.gamma + dt * r.gamma, s.psi + dt * r.psi};
  }

  // std::clamp(value, lo, hi) to the bit, NaN included: (value < lo ? lo : value), then (hi < that ? hi : that)
  static V Clamp(V value, V lo, V hi) { return L::Min(hi, L::Max(lo, value)); }

  // The blocks of lanes are stepped stage by stage together, so that the vector
  // sines and cosines of one block overlap those of the next (each is a chain of
  // dependent calls, bound by its latency).
  static void Rollout(const UavState& start, const HeldLanes& held, const Envelope& envelope, int substeps, double dt_s,
                      bool libm_trig, UavState* out, SubstepLanes* lanes, double* end_cos_pitch) {
    constexpr int kBlocks = kLanes / kWidth;
    const V g = L::Set1(envelope.gravity_mps2);
    const V dt = L::Set1(dt_s), half_dt = L::Set1(0.5 * dt_s), w = L::Set1(dt_s / 6.0), two = L::Set1(2.0);
    const V v_min = L::Set1(envelope.speed_min_mps), v_max = L::Set1(envelope.speed_max_mps);
    const V pitch_max = L::Set1(envelope.pitch_limit_rad), pitch_min = L::Set1(-envelope.pitch_limit_rad);
    V nx[kBlocks], nzc[kBlocks], nzs[kBlocks];
    LaneState<V> s[kBlocks], k1[kBlocks], k2[kBlocks], k3[kBlocks], k4[kBlocks];
    for (int b = 0; b < kBlocks; ++b) {
      nx[b] = L::Load(held.nx + b * kWidth);
      nzc[b] = L::Load(held.nz_cos_phi + b * kWidth);
      nzs[b] = L::Load(held.nz_sin_phi + b * kWidth);
      s[b] = {L::Set1(start.x_m),   L::Set1(start.y_m),       L::Set1(start.z_m),
              L::Set1(start.v_mps), L::Set1(start.gamma_rad), L::Set1(start.psi_rad)};
    }
    for (int k = 0; k < substeps; ++k) {
      for (int b = 0; b < kBlocks; ++b) {
        k1[b] = Derivative(s[b], nx[b], nzc[b], nzs[b], g, libm_trig);
        if (k > 0) EmitVelocity(k1[b], b * kWidth, lanes[k - 1]);
      }
      for (int b = 0; b < kBlocks; ++b)
        k2[b] = Derivative(Advance(s[b], k1[b], half_dt), nx[b], nzc[b], nzs[b], g, libm_trig);
      for (int b = 0; b < kBlocks; ++b)
        k3[b] = Derivative(Advance(s[b], k2[b], half_dt), nx[b], nzc[b], nzs[b], g, libm_trig);
      for (int b = 0; b < kBlocks; ++b)
        k4[b] = Derivative(Advance(s[b], k3[b], dt), nx[b], nzc[b], nzs[b], g, libm_trig);
      for (int b = 0; b < kBlocks; ++b) {
        LaneState<V>& t = s[b];
        t.x = t.x + w * (k1[b].x + two * (k2[b].x + k3[b].x) + k4[b].x);
        t.y = t.y + w * (k1[b].y + two * (k2[b].y + k3[b].y) + k4[b].y);
        t.z = t.z + w * (k1[b].z + two * (k2[b].z + k3[b].z) + k4[b].z);
        t.v = t.v + w * (k1[b].v + two * (k2[b].v + k3[b].v) + k4[b].v);
        t.gamma = t.gamma + w * (k1[b].gamma + two * (k2[b].gamma + k3[b].gamma) + k4[b].gamma);
        t.psi = t.psi + w * (k1[b].psi + two * (k2[b].psi + k3[b].psi) + k4[b].psi);
        t.v = Clamp(t.v, v_min, v_max);
        t.gamma = Clamp(t.gamma, pitch_min, pitch_max);
        Emit(t, b * kWidth, k, substeps, out, lanes[k]);
      }
    }
    for (int b = 0; b < kBlocks; ++b) {  // the last state's velocity and pitch cosine, which no next step gives
      V cos_gamma;
      EmitVelocity(Derivative(s[b], nx[b], nzc[b], nzs[b], g, libm_trig, &cos_gamma), b * kWidth, lanes[substeps - 1]);
      L::StoreUnaligned(end_cos_pitch + b * kWidth, cos_gamma);
    }
  }

  // Writes the velocities of the lanes' states after a substep: the position rates of
  // the step that starts from them (Derivative's horizontal speed times the heading's
  // sine and cosine, and speed times the pitch's sine, as Velocity computes them).
  static void EmitVelocity(const LaneState<V>& rate, int first, SubstepLanes& lanes) {
    L::Store(lanes.vel_x + first, rate.x);
    L::Store(lanes.vel_y + first, rate.y);
    L::Store(lanes.vel_z + first, rate.z);
  }

  // Writes the lanes' states after substep k to `lanes` and to `out` (actions first ..
  // first + kWidth - 1, the spare lane dropped), wrapping the headings to (-pi, pi] as
  // Rk4Step does.
  static void Emit(LaneState<V>& t, int first, int k, int substeps, UavState* out, SubstepLanes& lanes) {
    alignas(64) double gamma[kWidth], psi[kWidth];
    L::Store(lanes.x + first, t.x);
    L::Store(lanes.y + first, t.y);
    L::Store(lanes.z + first, t.z);
    L::Store(lanes.v + first, t.v);
    L::Store(gamma, t.gamma);
    L::Store(psi, t.psi);
    bool wrapped = false;
    for (int i = 0; i < kWidth; ++i) {
      if (psi[i] > std::numbers::pi || psi[i] <= -std::numbers::pi) {
        psi[i] = WrapPi(psi[i]);
        wrapped = true;
      }
      const int action = first + i;
      if (action < kLanes - 1)
        out[action * substeps + k] = {lanes.x[action], lanes.y[action], lanes.z[action],
                                      lanes.v[action], gamma[i],        psi[i]};
    }
    if (wrapped) t.psi = L::Load(psi);
  }
};

}  // namespace wingman::sim::rollout_lanes
