#include "sim/geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wingman::sim {

Vec3 Velocity(const UavState& s) {
  const double horizontal = s.v_mps * std::cos(s.gamma_rad);
  return {horizontal * std::sin(s.psi_rad), horizontal * std::cos(s.psi_rad), s.v_mps * std::sin(s.gamma_rad)};
}

namespace {

double AngleBetween(const Vec3& a, double a_norm, const Vec3& b, double b_norm) {
  if (a_norm <= 0.0 || b_norm <= 0.0) return std::numbers::pi / 2.0;
  return std::acos(std::clamp(Dot(a, b) / (a_norm * b_norm), -1.0, 1.0));
}

}  // namespace

double ClosestApproachSq(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1) {
  const Vec3 r0 = {b0.x - a0.x, b0.y - a0.y, b0.z - a0.z};
  const Vec3 dr = {b1.x - a1.x - r0.x, b1.y - a1.y - r0.y, b1.z - a1.z - r0.z};
  const double dr_sq = Dot(dr, dr);
  const double s = dr_sq > 0.0 ? std::clamp(-Dot(r0, dr) / dr_sq, 0.0, 1.0) : 0.0;
  const Vec3 r = {r0.x + s * dr.x, r0.y + s * dr.y, r0.z + s * dr.z};
  return Dot(r, r);
}

RelativeGeometry Relate(const UavState& u, const UavState& t) {
  const Vec3 p = LineOfSight(u, t);
  const double d = std::sqrt(Dot(p, p));
  const Vec3 vu = Velocity(u);
  const Vec3 vt = Velocity(t);
  RelativeGeometry g;
  g.distance_m = d;
  g.antenna_train_rad = AngleBetween(vu, u.v_mps, p, d);
  g.aspect_rad = AngleBetween(vt, t.v_mps, p, d);
  const double horizontal = std::hypot(p.x, p.y);
  g.los_pitch_rad = std::atan2(p.z, horizontal);
  g.los_yaw_rad = (horizontal > 0.0) ? std::atan2(p.x, p.y) : 0.0;
  g.closing_speed_mps = d > 0.0 ? Dot(vu, p) / d : 0.0;
  return g;
}

InterceptionTest::InterceptionTest(const InterceptionParams& params)
    : range_sq_m2(params.range_m * params.range_m),
      cos_antenna_train_max(std::cos(params.antenna_train_max_rad)),
      cos_aspect_max(std::cos(params.aspect_max_rad)) {}

bool InterceptionTest::operator()(const UavState& u, const UavState& t) const {
  const Vec3 p = LineOfSight(u, t);
  const double d_sq = Dot(p, p);
  if (d_sq >= range_sq_m2 || d_sq <= 0.0) return false;
  const double d = std::sqrt(d_sq);
  // alpha < max  <=>  cos(alpha) > cos(max) for angles in [0, pi]
  const Vec3 vu = Velocity(u);
  if (Dot(vu, p) <= cos_antenna_train_max * u.v_mps * d) return false;
  const Vec3 vt = Velocity(t);
  return Dot(vt, p) > cos_aspect_max * t.v_mps * d;
}

bool InterceptionTest::operator()(const UavState& u, const Vec3& vu, const UavState& t, const Vec3& vt) const {
  const Vec3 p = LineOfSight(u, t);
  const double d_sq = Dot(p, p);
  if (d_sq >= range_sq_m2 || d_sq <= 0.0) return false;
  const double d = std::sqrt(d_sq);
  if (Dot(vu, p) <= cos_antenna_train_max * u.v_mps * d) return false;
  return Dot(vt, p) > cos_aspect_max * t.v_mps * d;
}

}  // namespace wingman::sim
