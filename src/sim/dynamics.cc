#include "sim/dynamics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wingman::sim {

HeldControls Hold(const Controls& controls) {
  return {controls.nx, controls.nz * std::cos(controls.phi_rad), controls.nz * std::sin(controls.phi_rad)};
}

StateRate Derivative(const UavState& s, const HeldControls& held, double g) {
  const double sin_gamma = std::sin(s.gamma_rad);
  const double cos_gamma = std::cos(s.gamma_rad);
  const double sin_psi = std::sin(s.psi_rad);
  const double cos_psi = std::cos(s.psi_rad);
  const double horizontal_mps = s.v_mps * cos_gamma;
  return {horizontal_mps * sin_psi,
          horizontal_mps * cos_psi,
          s.v_mps * sin_gamma,
          g * (held.nx - sin_gamma),
          g / s.v_mps * (held.nz_cos_phi - cos_gamma),
          g * held.nz_sin_phi / horizontal_mps};
}

namespace {

UavState Advance(const UavState& s, const StateRate& r, double dt) {
  return {s.x_m + dt * r.dx_mps,
          s.y_m + dt * r.dy_mps,
          s.z_m + dt * r.dz_mps,
          s.v_mps + dt * r.dv_mps2,
          s.gamma_rad + dt * r.dgamma_radps,
          s.psi_rad + dt * r.dpsi_radps};
}

}  // namespace

double WrapPi(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (a > std::numbers::pi || a <= -std::numbers::pi) {
    a = std::remainder(a, kTwoPi);  // in [-pi, pi]
    if (a <= -std::numbers::pi) a += kTwoPi;
  }
  return a;
}

void Rk4Step(UavState& s, const HeldControls& held, double dt, const FlightParams& flight, StateRate* start_rate) {
  const double g = flight.gravity_mps2;
  const StateRate k1 = Derivative(s, held, g);
  if (start_rate != nullptr) *start_rate = k1;
  const StateRate k2 = Derivative(Advance(s, k1, 0.5 * dt), held, g);
  const StateRate k3 = Derivative(Advance(s, k2, 0.5 * dt), held, g);
  const StateRate k4 = Derivative(Advance(s, k3, dt), held, g);
  const double w = dt / 6.0;
  s.x_m += w * (k1.dx_mps + 2.0 * (k2.dx_mps + k3.dx_mps) + k4.dx_mps);
  s.y_m += w * (k1.dy_mps + 2.0 * (k2.dy_mps + k3.dy_mps) + k4.dy_mps);
  s.z_m += w * (k1.dz_mps + 2.0 * (k2.dz_mps + k3.dz_mps) + k4.dz_mps);
  s.v_mps += w * (k1.dv_mps2 + 2.0 * (k2.dv_mps2 + k3.dv_mps2) + k4.dv_mps2);
  s.gamma_rad += w * (k1.dgamma_radps + 2.0 * (k2.dgamma_radps + k3.dgamma_radps) + k4.dgamma_radps);
  s.psi_rad += w * (k1.dpsi_radps + 2.0 * (k2.dpsi_radps + k3.dpsi_radps) + k4.dpsi_radps);
  // the envelope: clamping after the step keeps RK4 smooth inside it
  s.v_mps = std::clamp(s.v_mps, flight.speed_min_mps, flight.speed_max_mps);
  s.gamma_rad = std::clamp(s.gamma_rad, -flight.pitch_limit_rad, flight.pitch_limit_rad);
  s.psi_rad = WrapPi(s.psi_rad);
}

int SubstepsPerDecision(const FlightParams& flight) {
  return std::max(1, static_cast<int>(std::lround(flight.decision_period_s / flight.substep_s)));
}

}  // namespace wingman::sim
