// Relative geometry between a UAV and its target (paper Fig. 2) and the
// interception rule (paper II-B).
#pragma once

#include "sim/model.h"
#include "sim/types.h"

namespace wingman::sim {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

inline double Dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

/// Velocity vector of a UAV, m/s, in the x-east y-north z-up frame.
Vec3 Velocity(const UavState& s);

/// P, the vector from `from` to `to`, metres.
inline Vec3 LineOfSight(const UavState& from, const UavState& to) {
  return {to.x_m - from.x_m, to.y_m - from.y_m, to.z_m - from.z_m};
}

inline Vec3 Position(const UavState& s) { return {s.x_m, s.y_m, s.z_m}; }

/// The smallest squared distance between two points moving linearly from a0 to
/// a1 and from b0 to b1 over the same interval: collisions between substeps
/// cannot tunnel through each other at closing speeds of 600 m/s.
double ClosestApproachSq(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1);

/// What the observation, the rewards and the interception rule read off a pair.
struct RelativeGeometry {
  double distance_m = 0.0;       // d = |P|
  double antenna_train_rad = 0;  // alpha_U: angle between v_U and P, in [0, pi]
  double aspect_rad = 0.0;       // alpha_T: angle between v_T and P, in [0, pi]
  double los_pitch_rad = 0.0;    // gamma_P: elevation of P, in [-pi/2, pi/2]
  double los_yaw_rad = 0.0;      // psi_P: heading of P clockwise from north, in (-pi, pi]
  double closing_speed_mps = 0;  // v_U . P / |P|: the velocity reward's numerator
};

/// The geometry of UAV `u` looking at target `t`. At zero distance the angles are
/// pi/2 (no direction is preferred).
RelativeGeometry Relate(const UavState& u, const UavState& t);

/// The interception thresholds pre-computed as cosines for the hot path.
struct InterceptionTest {
  explicit InterceptionTest(const InterceptionParams& params);
  /// True when `u` intercepts `t`: alpha_U < max, alpha_T < max and d < range,
  /// all strict.
  bool operator()(const UavState& u, const UavState& t) const;
  /// The same test with both velocities known (Velocity(u), Velocity(t)).
  bool operator()(const UavState& u, const Vec3& u_velocity, const UavState& t, const Vec3& t_velocity) const;

  double range_sq_m2;
  double cos_antenna_train_max;
  double cos_aspect_max;
};

}  // namespace wingman::sim
