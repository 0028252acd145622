#include "sim/reward.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/geometry.h"

namespace wingman::sim {

PursuitTerms PursuitShapingTerms(const UavState& u, const UavState& t, double d_opt_m, double d0_m, double v_max_mps) {
  const RelativeGeometry g = Relate(u, t);
  PursuitTerms terms;
  terms.angle = 1.0 - (g.antenna_train_rad + g.aspect_rad) / (2.0 * std::numbers::pi);
  terms.distance = std::exp(-std::abs(g.distance_m - d_opt_m) / d0_m);
  terms.velocity = g.closing_speed_mps / v_max_mps;
  return terms;
}

double PursuitShaping(const UavState& u, const UavState& t, const PursuitRewardParams& p, double v_max_mps) {
  const PursuitTerms terms = PursuitShapingTerms(u, t, p.d_opt_m, p.d0_m, v_max_mps);
  return p.w_angle * terms.angle + p.w_distance * terms.distance + p.w_velocity * terms.velocity;
}

double PursuitReward(const UavState& u, const UavState& t, Fate fate, const PursuitRewardParams& p, double v_max_mps) {
  switch (fate) {
    case Fate::kIntercepted:
      return p.r_intercepted;
    case Fate::kScored:
      return p.r_intercept;
    case Fate::kCrashed:
      return p.r_punish;
    case Fate::kFlying:
      break;
  }
  return PursuitShaping(u, t, p, v_max_mps);
}

double TeammateCrowdingCost(double nearest_teammate_m, const PursuitRewardParams& p) {
  if (p.teammate_clearance_m <= 0.0 || !(nearest_teammate_m < p.teammate_clearance_m)) return 0.0;
  return p.teammate_penalty * (1.0 - std::max(0.0, nearest_teammate_m) / p.teammate_clearance_m);
}

BaitTerms BaitShapingTerms(const UavState& u, const UavState& t, const BaitRewardParams& p,
                           double interception_range_m) {
  const RelativeGeometry g = Relate(u, t);
  BaitTerms terms;
  terms.angle = 2.0 * std::exp(-std::abs(g.aspect_rad - p.alpha_opt_rad) / p.alpha0_rad) - 1.0;
  terms.distance = std::exp(-std::abs(g.distance_m - p.d_opt_m) / p.d0_m);
  terms.in_cone = g.distance_m < interception_range_m && g.antenna_train_rad > std::numbers::pi / 2.0;
  return terms;
}

double BaitReward(const UavState& u, const UavState& t, Fate fate, const BaitRewardParams& p,
                  double interception_range_m) {
  switch (fate) {
    case Fate::kIntercepted:
      return p.r_intercepted;
    case Fate::kCrashed:
      return p.r_punish;
    case Fate::kScored:
    case Fate::kFlying:
      break;
  }
  const BaitTerms terms = BaitShapingTerms(u, t, p, interception_range_m);
  return p.w_angle * terms.angle + p.w_distance * terms.distance - (terms.in_cone ? p.cone_penalty : 0.0);
}

}  // namespace wingman::sim
