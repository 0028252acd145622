#include "sim/scripted.h"

#include <cmath>

#include "sim/actions.h"

namespace wingman::sim {

void StraightPolicy::Decide(const Engagement& e, Team team, std::span<Controls> controls) {
  for (int id = 0; id < e.uav_count(); ++id) {
    const Uav& u = e.uav(id);
    if (u.team != team || !u.alive) continue;
    controls[id] = {std::sin(u.state.gamma_rad), std::cos(u.state.gamma_rad), 0.0};
  }
}

void CirclePolicy::Reset(const Engagement& e, Team team, std::uint64_t seed) {
  Rng rng(seed);
  const ScriptedParams& p = e.model().scripted;
  signed_radius_m_.assign(e.uav_count(), 0.0);
  for (int id = 0; id < e.uav_count(); ++id) {
    if (e.uav(id).team != team) continue;
    const double radius = rng.Uniform(p.circle_radius_min_m, p.circle_radius_max_m);
    const double side = rng.UniformInt(2) == 0 ? -1.0 : 1.0;
    signed_radius_m_[id] = side * radius;
  }
}

void CirclePolicy::Decide(const Engagement& e, Team team, std::span<Controls> controls) {
  const double g = e.model().flight.gravity_mps2;
  for (int id = 0; id < e.uav_count(); ++id) {
    const Uav& u = e.uav(id);
    if (u.team != team || !u.alive) continue;
    const double radius = std::abs(signed_radius_m_[id]);
    const double side = signed_radius_m_[id] < 0.0 ? -1.0 : 1.0;
    // level turn of radius R at speed v: tan(phi) = v^2 / (g R), n_z = 1 / cos(phi);
    // the pitch terms hold the flight-path angle while turning
    const double bank = std::atan(u.state.v_mps * u.state.v_mps / (g * radius));
    controls[id] = {std::sin(u.state.gamma_rad), std::cos(u.state.gamma_rad) / std::cos(bank), side * bank};
  }
}

void RandomPolicy::Reset(const Engagement& e, Team team, std::uint64_t seed) {
  (void)team;
  rng_ = Rng(seed);
  action_.assign(e.uav_count(), ActionIndex(Direction::kStraight, Throttle::kHold));
  next_draw_s_.assign(e.uav_count(), 0.0);
}

void RandomPolicy::Decide(const Engagement& e, Team team, std::span<Controls> controls) {
  const AirspaceParams& air = e.model().airspace;
  constexpr double kFloorMargin_m = 2500.0;
  constexpr double kCeilingMargin_m = 3000.0;
  for (int id = 0; id < e.uav_count(); ++id) {
    const Uav& u = e.uav(id);
    if (u.team != team || !u.alive) continue;
    if (e.time_s() >= next_draw_s_[id] - 1e-9) {
      next_draw_s_[id] = e.time_s() + e.model().scripted.random_hold_s;
      int a;
      do {
        a = static_cast<int>(rng_.UniformInt(kActionCount));
      } while ((a / 3 == static_cast<int>(Direction::kDive) && u.state.z_m < air.altitude_min_m + kFloorMargin_m) ||
               (a / 3 == static_cast<int>(Direction::kClimb) && u.state.z_m > air.altitude_max_m - kCeilingMargin_m));
      action_[id] = a;
    }
    // envelope protection: pointing out of a margin, it recovers first
    int flown = action_[id];
    if (u.state.z_m < air.altitude_min_m + kFloorMargin_m && u.state.gamma_rad < 0.0)
      flown = ActionIndex(Direction::kClimb, Throttle::kHold);
    else if (u.state.z_m > air.altitude_max_m - kCeilingMargin_m && u.state.gamma_rad > 0.0)
      flown = ActionIndex(Direction::kDive, Throttle::kHold);
    controls[id] = ActionControls(flown);
  }
}

}  // namespace wingman::sim
