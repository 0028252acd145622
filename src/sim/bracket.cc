#include "sim/bracket.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "sim/dynamics.h"
#include "sim/geometry.h"

namespace wingman::sim {

namespace {

// Bearing of `p` seen from `centre` in the horizontal plane (atan2 of north over east).
double Bearing(const UavState& centre, const UavState& p) { return std::atan2(p.y_m - centre.y_m, p.x_m - centre.x_m); }

constexpr double kMaxStepRad = 30.0 * std::numbers::pi / 180.0;

}  // namespace

double BracketAngle(const UavState& target, const UavState& lead, const UavState& red) {
  return std::abs(WrapPi(Bearing(target, red) - Bearing(target, lead)));
}

const Scores& Bracket::Score(const Engagement& e, int id, int target, int lead, double radius_m) {
  // the target where it will be at the period's end, flying on as it flies now
  UavState t = e.uav(target).state;
  const Vec3 v = Velocity(t);
  const double dt = e.model().flight.decision_period_s;
  t.x_m += v.x * dt;
  t.y_m += v.y * dt;
  t.z_m += v.z * dt;
  const double own_bearing = Bearing(t, e.uav(id).state);
  const double wanted = lead < 0 ? 0.0 : WrapPi(Bearing(t, e.uav(lead).state) + std::numbers::pi - own_bearing);
  const double aim = own_bearing + std::clamp(wanted, -kMaxStepRad, kMaxStepRad);
  const Vec3 point{t.x_m + radius_m * std::cos(aim), t.y_m + radius_m * std::sin(aim), t.z_m};
  own_.Compute(e.uav(id).state, e.model());
  for (int i = 0; i < kActionCount; ++i) {
    const UavState& end = own_.End(i);
    scores_[i] = own_.LeavesAirspace(i) ? -std::numeric_limits<double>::infinity()
                                        : -std::hypot(end.x_m - point.x, end.y_m - point.y, end.z_m - point.z);
  }
  return scores_;
}

}  // namespace wingman::sim
