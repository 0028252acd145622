// The 13-number observation of a (UAV, target) pair (paper eq. 10), normalised.
#pragma once

#include <array>
#include <span>

#include "sim/model.h"
#include "sim/types.h"

namespace wingman::sim {

inline constexpr int kObservationSize = 13;
using Observation = std::array<float, kObservationSize>;

/// (z_U, v_U, gamma_U, psi_U, z_T, v_T, gamma_T, psi_T, alpha_U, alpha_T, d,
/// gamma_P, psi_P), each scaled to about [-1, 1]:
///   z      -> (z - mid) / half-height of the airspace    [-1, 1]
///   v      -> (v - mid) / half-range of the speed limits [-1, 1]
///   gamma  -> gamma / (pi/2)                             [-1, 1]
///   psi    -> psi / pi                                   (-1, 1]
///   alpha  -> 2 alpha / pi - 1                           [-1, 1]
///   d      -> d / 10 km - 1, clipped to 3 (d <= 40 km)   [-1, 3]
Observation Observe(const UavState& uav, const UavState& target, const Model& model);

/// One UAV's own part of the observation (z, v, gamma, psi scaled as above).
std::array<float, 4> ObserveOwnState(const UavState& uav, const Model& model);

}  // namespace wingman::sim
