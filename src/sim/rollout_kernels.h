// The 15 one-period rollouts of one UAV (sim/matrix_game.h's ActionRollouts, what the
// matrix game, the shield and the free fighter score) integrated together: the actions
// are lanes of a structure of arrays, stepped by AVX-512 or AVX2 with glibc's vector
// math (libmvec) for the sines and cosines, chosen at run time as the MLP's panel
// kernels are; the scalar reference is the engagement's own Rk4Step, action by action.
//
// The lanes do the scalar reference's arithmetic in its order (no FMA contraction), so
// with glibc's scalar sin and cos (Trig::kLibm) they agree with it to the bit; libmvec's
// sin and cos are within 4 ulp of the exact values, and the rollouts within the tolerance
// tests/sim/rollout_kernels_test.cc states (docs/speed.md, issue 32 item 1).
#pragma once

#include <span>
#include <string_view>

#include "sim/geometry.h"
#include "sim/lanes.h"
#include "sim/model.h"
#include "sim/types.h"

namespace wingman::sim {

enum class SimdKernel {
  kBest,    // the fastest this CPU runs
  kScalar,  // the scalar reference (Rk4Step, action by action)
  kAvx2,    // AVX2, 4 lanes (libmvec's AVX2 functions need FMA too)
  kAvx512,  // AVX-512F, 8 lanes
};

/// Where a SIMD kernel's sines and cosines come from.
enum class Trig {
  kVector,  // libmvec, a vector at a time (what the engagement flies)
  kLibm,    // glibc's scalar sin and cos, lane by lane: the scalar reference to the bit (tests)
};

/// Whether this CPU runs `kernel` (kBest and kScalar always).
bool SimdKernelSupported(SimdKernel kernel);
/// `kernel`, with kBest replaced by the fastest supported one.
SimdKernel ResolveSimdKernel(SimdKernel kernel);
std::string_view SimdKernelName(SimdKernel kernel);
/// The kernel a name gives ("best", "scalar", "avx2", "avx512"); throws
/// std::invalid_argument naming the expected ones, or when this CPU lacks it.
SimdKernel ParseSimdKernel(std::string_view name);

/// The kernel ActionRollouts flies: the environment's WINGMAN_SIMD if set (read
/// once; a bad value throws from here with one line), else the fastest supported.
SimdKernel ActiveRolloutKernel();
/// Sets the process's rollout kernel (benchmarks comparing kernels in one run);
/// throws std::invalid_argument when this CPU lacks it.
void SetActiveRolloutKernel(SimdKernel kernel);

/// Flies each of the 15 actions from `start` for `substeps` RK4 steps of `dt_s`
/// (the flight envelope applied after each, as Rk4Step does): `out[a * substeps + k]`
/// is action a's state after substep k (15 * substeps entries), and `lanes[k]` every
/// action's position, velocity (sim/geometry.h's Velocity; the next step's sines and
/// cosines give it) and speed after substep k (substeps entries); `end_cos_pitch[a]`
/// is cos of action a's last pitch (kLanes entries).
void RolloutActions(const UavState& start, const FlightParams& flight, int substeps, double dt_s,
                    std::span<UavState> out, std::span<SubstepLanes> lanes, std::span<double> end_cos_pitch,
                    SimdKernel kernel, Trig trig = Trig::kVector);

/// A SIMD kernel's first events of own action i (its rollout `own`, from `own_start`)
/// against every opponent action (`opp`, from `opp_start`): `events[j]` for j < 15, in
/// MatrixGame::FirstEvent's order of operations and precedence, so to its bits (the
/// airspace exit and the pruning distance are the caller's). `events` holds kLanes.
/// kScalar is refused: its reference is MatrixGame::FirstEvent, pair by pair.
void FirstEventRow(const UavState& own_start, std::span<const SubstepLanes> own, int i, const UavState& opp_start,
                   std::span<const SubstepLanes> opp, const EventRules& rules, std::span<LaneEvent> events,
                   SimdKernel kernel);
/// FirstEventRow's twin with the roles of lanes swapped: every own action against
/// opponent action j (`events[i]` for i < 15; the airspace exit is the caller's).
void FirstEventColumn(const UavState& own_start, std::span<const SubstepLanes> own, const UavState& opp_start,
                      std::span<const SubstepLanes> opp, int j, const EventRules& rules, std::span<LaneEvent> events,
                      SimdKernel kernel);
/// A SIMD kernel's InterceptionTest (range, cos limits) of every action's state in
/// `lanes` against action `index`'s in `single` (`lanes_intercept`: whether the lanes
/// are the interceptors, else the targets): bit j set where the test holds for action j.
/// kScalar is refused, as for FirstEventRow.
unsigned InterceptsLanes(const SubstepLanes& lanes, const SubstepLanes& single, int index, bool lanes_intercept,
                         double range_sq_m2, double cos_antenna_train_max, double cos_aspect_max, SimdKernel kernel);

/// The matrix game's pursuit shaping (MatrixGame::Payoff where nothing happens in the
/// period) of own action i against every opponent action: out[j] for j < 15, `out`
/// holding kLanes values.
void PursuitShapingRow(const EndLanes& own, int i, const EndLanes& opp, const ShapingWeights& weights,
                       std::span<double> out, SimdKernel kernel, Trig trig = Trig::kVector);
/// One entry of that row, the scalar reference: w_angle r_angle + w_distance r_distance +
/// w_velocity r_velocity of the end states (sim/reward.h's PursuitShapingTerms).
double PursuitShapingPayoff(const EndLanes& own, int i, const EndLanes& opp, int j, const ShapingWeights& weights);

}  // namespace wingman::sim
