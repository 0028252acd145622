#include "sim/rollout_kernels.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sim/actions.h"
#include "sim/dynamics.h"
#include "sim/rollout_lanes.h"

namespace wingman::sim {
namespace {

using rollout_lanes::HeldLanes;

// The actions' held controls, computed once (each costs a sine and a cosine).
const HeldLanes& ActionHeldLanes() {
  static const HeldLanes lanes = [] {
    HeldLanes h{};
    for (int lane = 0; lane < kLanes; ++lane) {
      const HeldControls held = Hold(ActionControls(lane < kActionCount ? lane : 0));
      h.nx[lane] = held.nx;
      h.nz_cos_phi[lane] = held.nz_cos_phi;
      h.nz_sin_phi[lane] = held.nz_sin_phi;
    }
    return h;
  }();
  return lanes;
}

void RolloutScalar(const UavState& start, const FlightParams& flight, int substeps, double dt_s, UavState* out,
                   SubstepLanes* lanes, double* end_cos_pitch) {
  const HeldLanes& h = ActionHeldLanes();
  for (int a = 0; a < kActionCount; ++a) {
    const HeldControls held{h.nx[a], h.nz_cos_phi[a], h.nz_sin_phi[a]};
    UavState s = start;
    StateRate rate{};
    const auto set_velocity = [&](int k, const Vec3& v) {
      lanes[k].vel_x[a] = v.x;
      lanes[k].vel_y[a] = v.y;
      lanes[k].vel_z[a] = v.z;
    };
    for (int k = 0; k < substeps; ++k) {
      Rk4Step(s, held, dt_s, flight, &rate);
      if (k > 0) set_velocity(k - 1, {rate.dx_mps, rate.dy_mps, rate.dz_mps});
      out[a * substeps + k] = s;
      lanes[k].x[a] = s.x_m;
      lanes[k].y[a] = s.y_m;
      lanes[k].z[a] = s.z_m;
      lanes[k].v[a] = s.v_mps;
    }
    set_velocity(substeps - 1, Velocity(s));
    end_cos_pitch[a] = std::cos(s.gamma_rad);
  }
  end_cos_pitch[kLanes - 1] = end_cos_pitch[0];
  for (int k = 0; k < substeps; ++k)  // the spare lane, as the SIMD kernels fly it: action 0
    for (double* lane :
         {lanes[k].x, lanes[k].y, lanes[k].z, lanes[k].vel_x, lanes[k].vel_y, lanes[k].vel_z, lanes[k].v})
      lane[kLanes - 1] = lane[0];
}

#ifdef WINGMAN_SIMD_KERNELS
// The kernels of a supported SIMD kernel (kBest resolved).
const rollout_lanes::KernelTable& Table(SimdKernel kernel) {
  return ResolveSimdKernel(kernel) == SimdKernel::kAvx512 ? rollout_lanes::Avx512Kernels()
                                                          : rollout_lanes::Avx2Kernels();
}
#endif

void RequireSimd(SimdKernel kernel, const char* what) {
  if (!SimdKernelSupported(kernel))
    throw std::invalid_argument(std::string(what) + ": this CPU does not run " + std::string(SimdKernelName(kernel)));
  const SimdKernel k = ResolveSimdKernel(kernel);
  if (k != SimdKernel::kAvx2 && k != SimdKernel::kAvx512)
    throw std::invalid_argument(std::string(what) + ": a SIMD kernel only (the scalar reference is pair by pair)");
}

SimdKernel KernelFromEnvironment() {
  const char* name = std::getenv("WINGMAN_SIMD");
  if (name == nullptr || *name == '\0') return ResolveSimdKernel(SimdKernel::kBest);
  try {
    return ResolveSimdKernel(ParseSimdKernel(name));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("WINGMAN_SIMD: ") + e.what());
  }
}

std::atomic<SimdKernel>& ActiveKernelSlot() {
  static std::atomic<SimdKernel> slot{KernelFromEnvironment()};
  return slot;
}

}  // namespace

bool SimdKernelSupported(SimdKernel kernel) {
  switch (kernel) {
    case SimdKernel::kBest:
    case SimdKernel::kScalar:
      return true;
#ifdef WINGMAN_SIMD_KERNELS
    case SimdKernel::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case SimdKernel::kAvx512:
      return __builtin_cpu_supports("avx512f");
#endif
    default:
      return false;
  }
}

SimdKernel ResolveSimdKernel(SimdKernel kernel) {
  if (kernel != SimdKernel::kBest) return kernel;
  for (SimdKernel k : {SimdKernel::kAvx512, SimdKernel::kAvx2})
    if (SimdKernelSupported(k)) return k;
  return SimdKernel::kScalar;
}

std::string_view SimdKernelName(SimdKernel kernel) {
  switch (kernel) {
    case SimdKernel::kBest:
      return "best";
    case SimdKernel::kScalar:
      return "scalar";
    case SimdKernel::kAvx2:
      return "avx2";
    case SimdKernel::kAvx512:
      return "avx512";
  }
  return "?";
}

SimdKernel ParseSimdKernel(std::string_view name) {
  for (SimdKernel k : {SimdKernel::kBest, SimdKernel::kScalar, SimdKernel::kAvx2, SimdKernel::kAvx512}) {
    if (name != SimdKernelName(k)) continue;
    if (!SimdKernelSupported(k))
      throw std::invalid_argument("'" + std::string(name) + "' is not supported by this CPU (it runs best, scalar" +
                                  (SimdKernelSupported(SimdKernel::kAvx2) ? ", avx2" : "") +
                                  (SimdKernelSupported(SimdKernel::kAvx512) ? ", avx512" : "") + ")");
    return k;
  }
  throw std::invalid_argument("unknown SIMD kernel '" + std::string(name) +
                              "'; expected one of best, scalar, avx2, avx512");
}

SimdKernel ActiveRolloutKernel() { return ActiveKernelSlot().load(std::memory_order_relaxed); }

void SetActiveRolloutKernel(SimdKernel kernel) {
  if (!SimdKernelSupported(kernel))
    throw std::invalid_argument("SetActiveRolloutKernel: this CPU does not run " + std::string(SimdKernelName(kernel)));
  ActiveKernelSlot().store(ResolveSimdKernel(kernel), std::memory_order_relaxed);
}

void RolloutActions(const UavState& start, const FlightParams& flight, int substeps, double dt_s,
                    std::span<UavState> out, std::span<SubstepLanes> lanes, std::span<double> end_cos_pitch,
                    SimdKernel kernel, Trig trig) {
  const std::size_t steps = static_cast<std::size_t>(std::max(substeps, 0));
  if (substeps < 1 || out.size() < static_cast<std::size_t>(kActionCount) * steps || lanes.size() < steps ||
      end_cos_pitch.size() < kLanes)
    throw std::invalid_argument(
        "RolloutActions: out must hold 15 states and lanes one entry per substep, and substeps be at least 1");
  if (!SimdKernelSupported(kernel))
    throw std::invalid_argument("RolloutActions: this CPU does not run " + std::string(SimdKernelName(kernel)));
  kernel = ResolveSimdKernel(kernel);
#ifdef WINGMAN_SIMD_KERNELS
  if (kernel == SimdKernel::kAvx2 || kernel == SimdKernel::kAvx512) {
    const rollout_lanes::Envelope envelope{flight.gravity_mps2, flight.speed_min_mps, flight.speed_max_mps,
                                           flight.pitch_limit_rad};
    Table(kernel).rollout(start, ActionHeldLanes(), envelope, substeps, dt_s, trig == Trig::kLibm, out.data(),
                          lanes.data(), end_cos_pitch.data());
    return;
  }
#endif
  RolloutScalar(start, flight, substeps, dt_s, out.data(), lanes.data(), end_cos_pitch.data());
}

void FirstEventRow(const UavState& own_start, std::span<const SubstepLanes> own, int i, const UavState& opp_start,
                   std::span<const SubstepLanes> opp, const EventRules& rules, std::span<LaneEvent> events,
                   SimdKernel kernel) {
  RequireSimd(kernel, "FirstEventRow");
  if (own.empty() || own.size() != opp.size() || i < 0 || i >= kActionCount || events.size() < kLanes)
    throw std::invalid_argument("FirstEventRow: two rollouts of the same substeps, an action and 16 events expected");
#ifdef WINGMAN_SIMD_KERNELS
  Table(kernel).event_row(own_start, own.data(), i, opp_start, opp.data(), static_cast<int>(own.size()), rules,
                          reinterpret_cast<unsigned char*>(events.data()));
#endif
}

void FirstEventColumn(const UavState& own_start, std::span<const SubstepLanes> own, const UavState& opp_start,
                      std::span<const SubstepLanes> opp, int j, const EventRules& rules, std::span<LaneEvent> events,
                      SimdKernel kernel) {
  RequireSimd(kernel, "FirstEventColumn");
  if (own.empty() || own.size() != opp.size() || j < 0 || j >= kActionCount || events.size() < kLanes)
    throw std::invalid_argument(
        "FirstEventColumn: two rollouts of the same substeps, an action and 16 events expected");
#ifdef WINGMAN_SIMD_KERNELS
  Table(kernel).event_column(own_start, own.data(), opp_start, opp.data(), j, static_cast<int>(own.size()), rules,
                             reinterpret_cast<unsigned char*>(events.data()));
#endif
}

unsigned InterceptsLanes(const SubstepLanes& lanes, const SubstepLanes& single, int index, bool lanes_intercept,
                         double range_sq_m2, double cos_antenna_train_max, double cos_aspect_max, SimdKernel kernel) {
  RequireSimd(kernel, "InterceptsLanes");
  if (index < 0 || index >= kActionCount) throw std::invalid_argument("InterceptsLanes: index must be an action");
#ifdef WINGMAN_SIMD_KERNELS
  return Table(kernel).intercepts(lanes, single, index, lanes_intercept, range_sq_m2, cos_antenna_train_max,
                                  cos_aspect_max);
#else
  return 0;
#endif
}

double PursuitShapingPayoff(const EndLanes& own, int i, const EndLanes& opp, int j, const ShapingWeights& w) {
  const double lx = opp.x[j] - own.x[i], ly = opp.y[j] - own.y[i], lz = opp.z[j] - own.z[i];
  const double d = std::sqrt(lx * lx + ly * ly + lz * lz);
  double antenna_train = std::numbers::pi / 2.0, aspect = std::numbers::pi / 2.0, closing = 0.0;
  if (d > 0.0) {
    antenna_train = std::acos(std::clamp((own.dir_x[i] * lx + own.dir_y[i] * ly + own.dir_z[i] * lz) / d, -1.0, 1.0));
    aspect = std::acos(std::clamp((opp.dir_x[j] * lx + opp.dir_y[j] * ly + opp.dir_z[j] * lz) / d, -1.0, 1.0));
    closing = (own.vel_x[i] * lx + own.vel_y[i] * ly + own.vel_z[i] * lz) / d;
  }
  const double r_angle = 1.0 - (antenna_train + aspect) / (2.0 * std::numbers::pi);
  const double r_distance = std::exp(-std::abs(d - w.d_opt_m) / w.d0_m);
  const double r_velocity = closing / w.speed_max_mps;
  return w.w_angle * r_angle + w.w_distance * r_distance + w.w_velocity * r_velocity;
}

void PursuitShapingRow(const EndLanes& own, int i, const EndLanes& opp, const ShapingWeights& weights,
                       std::span<double> out, SimdKernel kernel, Trig trig) {
  if (i < 0 || i >= kActionCount || out.size() < static_cast<std::size_t>(kLanes))
    throw std::invalid_argument("PursuitShapingRow: i must be an action and out hold 16 values");
  if (!SimdKernelSupported(kernel))
    throw std::invalid_argument("PursuitShapingRow: this CPU does not run " + std::string(SimdKernelName(kernel)));
  kernel = ResolveSimdKernel(kernel);
#ifdef WINGMAN_SIMD_KERNELS
  if (kernel == SimdKernel::kAvx2 || kernel == SimdKernel::kAvx512) {
    Table(kernel).shaping_row(own, i, opp, weights, trig == Trig::kLibm, out.data());
    return;
  }
#endif
  for (int j = 0; j < kLanes; ++j) out[j] = PursuitShapingPayoff(own, i, opp, j, weights);
}

}  // namespace wingman::sim
