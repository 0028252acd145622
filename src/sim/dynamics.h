// 3-DOF point-mass dynamics (paper eq. 1-2) and the RK4 integrator.
#pragma once

#include "sim/model.h"
#include "sim/types.h"

namespace wingman::sim {

/// Controls pre-processed once per decision: the trigonometry of the held roll.
struct HeldControls {
  double nx = 0.0;
  double nz_cos_phi = 1.0;
  double nz_sin_phi = 0.0;
};

HeldControls Hold(const Controls& controls);

/// d/dt of [x, y, z, v, gamma, psi].
struct StateRate {
  double dx_mps, dy_mps, dz_mps, dv_mps2, dgamma_radps, dpsi_radps;
};

/// The right-hand side of eq. 1-2 at `state` under `held` controls.
StateRate Derivative(const UavState& state, const HeldControls& held, double gravity_mps2);

/// Advances `state` by dt with one classical RK4 step, then clamps speed and pitch
/// to the flight envelope and wraps the heading to (-pi, pi]. `start_rate`, when
/// given, receives the rate at the state it started from (its first three
/// components are that state's velocity, as sim/geometry.h's Velocity gives it).
void Rk4Step(UavState& state, const HeldControls& held, double dt_s, const FlightParams& flight,
             StateRate* start_rate = nullptr);

/// Heading wrapped to (-pi, pi].
double WrapPi(double angle_rad);

/// Substeps in one decision period (decision_period_s / substep_s, rounded).
int SubstepsPerDecision(const FlightParams& flight);

}  // namespace wingman::sim
