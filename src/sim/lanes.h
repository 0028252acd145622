// Plain structures of arrays that the SIMD kernels (sim/rollout_kernels.h) read and
// write: one lane per action, the 15 actions and a spare (a copy of action 0), so that
// whole AVX-512 and AVX2 vectors cover them.
#pragma once

namespace wingman::sim {

inline constexpr int kLanes = 16;

/// One UAV's state at the end of each action's rollout, and its velocity (unit and m/s).
struct EndLanes {
  alignas(64) double x[kLanes];
  alignas(64) double y[kLanes];
  alignas(64) double z[kLanes];
  alignas(64) double dir_x[kLanes];
  alignas(64) double dir_y[kLanes];
  alignas(64) double dir_z[kLanes];
  alignas(64) double vel_x[kLanes];
  alignas(64) double vel_y[kLanes];
  alignas(64) double vel_z[kLanes];
};

/// Every action's state after one substep: position, velocity and speed, by lane.
struct SubstepLanes {
  alignas(64) double x[kLanes];
  alignas(64) double y[kLanes];
  alignas(64) double z[kLanes];
  alignas(64) double vel_x[kLanes];
  alignas(64) double vel_y[kLanes];
  alignas(64) double vel_z[kLanes];
  alignas(64) double v[kLanes];
};

/// What the first event of a rollout pair is judged by (sim::MatrixGame::FirstEvent).
struct EventRules {
  bool collisions;               // !MatrixGameParams::plain
  bool interceptions;            // false: a teammate, only collisions
  bool at_decisions_only;        // InterceptionParams::at_decisions_only
  double collision_sq_m2;        // AirspaceParams::collision_distance_m squared
  double collision_horizon_s;    // MatrixGameParams::collision_horizon_s
  double range_sq_m2;            // InterceptionTest's
  double cos_antenna_train_max;  // InterceptionTest's
  double cos_aspect_max;         // InterceptionTest's
};

/// The first event codes a row of pairs gets (sim::PeriodEvent's kNone, kCollision,
/// kIntercepts, kIntercepted).
enum LaneEvent : unsigned char { kLaneNone = 0, kLaneCollision = 1, kLaneIntercepts = 2, kLaneIntercepted = 3 };

/// What the matrix game's pursuit shaping weighs (MatrixGameParams, FlightParams::speed_max_mps).
struct ShapingWeights {
  double w_angle, w_distance, w_velocity, d_opt_m, d0_m, speed_max_mps;
};

}  // namespace wingman::sim
