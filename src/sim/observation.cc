#include "sim/observation.h"

#include <algorithm>
#include <numbers>

#include "sim/geometry.h"

namespace wingman::sim {

namespace {
constexpr double kDistanceScale_m = 10000.0;
constexpr double kDistanceClip = 3.0;
}  // namespace

std::array<float, 4> ObserveOwnState(const UavState& u, const Model& model) {
  const double z_mid = 0.5 * (model.airspace.altitude_max_m + model.airspace.altitude_min_m);
  const double z_half = 0.5 * (model.airspace.altitude_max_m - model.airspace.altitude_min_m);
  const double v_mid = 0.5 * (model.flight.speed_max_mps + model.flight.speed_min_mps);
  const double v_half = 0.5 * (model.flight.speed_max_mps - model.flight.speed_min_mps);
  return {static_cast<float>((u.z_m - z_mid) / z_half), static_cast<float>((u.v_mps - v_mid) / v_half),
          static_cast<float>(u.gamma_rad / (std::numbers::pi / 2.0)), static_cast<float>(u.psi_rad / std::numbers::pi)};
}

Observation Observe(const UavState& u, const UavState& t, const Model& model) {
  constexpr double kHalfPi = std::numbers::pi / 2.0;
  constexpr double kPi = std::numbers::pi;
  const RelativeGeometry g = Relate(u, t);
  const std::array<float, 4> own = ObserveOwnState(u, model), other = ObserveOwnState(t, model);
  const double relative[kObservationSize - 8] = {
      g.antenna_train_rad / kHalfPi - 1.0,
      g.aspect_rad / kHalfPi - 1.0,
      std::min(g.distance_m / kDistanceScale_m - 1.0, kDistanceClip),
      g.los_pitch_rad / kHalfPi,
      g.los_yaw_rad / kPi,
  };
  Observation obs;
  std::copy(own.begin(), own.end(), obs.begin());
  std::copy(other.begin(), other.end(), obs.begin() + 4);
  for (int i = 0; i < kObservationSize - 8; ++i) obs[8 + i] = static_cast<float>(relative[i]);
  return obs;
}

}  // namespace wingman::sim
