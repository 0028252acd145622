// Internal to the SIMD kernels (sim/rollout_kernels.h): the first event of one own action's
// rollout against every opponent action's, the opponent's actions as lanes, in
// MatrixGame::FirstEvent's order of operations and precedence (no transcendental
// function: the lanes give its bits), and InterceptionTest over lanes.
#pragma once

#include "sim/lanes.h"
#include "sim/types.h"

namespace wingman::sim::rollout_lanes {

/// `L` as Lanes takes it, plus the comparison masks LessMask, LessEqualMask, GreaterMask,
/// GreaterEqualMask (ordered: false where either is NaN), bit i for lane i.
template <typename L>
struct EventLanes {
  using V = typename L::V;
  static constexpr int kWidth = L::kWidth;
  static constexpr unsigned kAll = (1u << kWidth) - 1u;

  struct Point {
    V x, y, z;
  };

  static V Dot(const Point& a, const Point& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
  static Point Minus(const Point& a, const Point& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }

  // sim::ClosestApproachSq
  static V ClosestApproachSq(const Point& a0, const Point& a1, const Point& b0, const Point& b1) {
    const V zero = L::Set1(0.0), one = L::Set1(1.0);
    const Point r0 = Minus(b0, a0);
    const Point dr = {b1.x - a1.x - r0.x, b1.y - a1.y - r0.y, b1.z - a1.z - r0.z};
    const V dr_sq = Dot(dr, dr);
    const V s = L::IfPositive(dr_sq, L::Min(one, L::Max(zero, -Dot(r0, dr) / dr_sq)), zero);
    const Point r = {r0.x + s * dr.x, r0.y + s * dr.y, r0.z + s * dr.z};
    return Dot(r, r);
  }

  // sim::InterceptionTest: whether u intercepts t (u at `u`, velocity `uv`, speed `u_speed`)
  static unsigned Intercepts(const Point& u, const Point& uv, V u_speed, const Point& t, const Point& tv, V t_speed,
                             double range_sq_m2, double cos_antenna_train_max, double cos_aspect_max) {
    const Point p = Minus(t, u);
    const V d_sq = Dot(p, p);
    const unsigned outside = L::GreaterEqualMask(d_sq, L::Set1(range_sq_m2)) | L::LessEqualMask(d_sq, L::Set1(0.0));
    if ((~outside & kAll) == 0) return 0;  // no lane in range: the cones need not be looked at
    const V d = L::Sqrt(d_sq);
    const unsigned off_nose = L::LessEqualMask(Dot(uv, p), L::Set1(cos_antenna_train_max) * u_speed * d);
    const unsigned behind = L::GreaterMask(Dot(tv, p), L::Set1(cos_aspect_max) * t_speed * d);
    return ~outside & ~off_nose & behind & kAll;
  }

  static Point Broadcast(double x, double y, double z) { return {L::Set1(x), L::Set1(y), L::Set1(z)}; }
  static Point LoadPosition(const SubstepLanes& s, int first) {
    return {L::Load(s.x + first), L::Load(s.y + first), L::Load(s.z + first)};
  }
  static Point LoadVelocity(const SubstepLanes& s, int first) {
    return {L::Load(s.vel_x + first), L::Load(s.vel_y + first), L::Load(s.vel_z + first)};
  }

  static void Set(unsigned mask, LaneEvent event, unsigned char* events) {
    if (mask == 0) return;  // the usual case
    for (int i = 0; i < kWidth; ++i)
      if ((mask >> i) & 1u) events[i] = event;
  }

  // One side of a pair at one substep: the actions as lanes (kLanesSide), or the one
  // action `index` broadcast to every lane.
  template <bool kLanesSide>
  struct Side {
    const SubstepLanes* path;  // by substep
    int index;                 // the action, when not kLanesSide
    Point Position(int k, int first) const {
      const SubstepLanes& s = path[k];
      if constexpr (kLanesSide) return LoadPosition(s, first);
      return Broadcast(s.x[index], s.y[index], s.z[index]);
    }
    Point Velocity(int k, int first) const {
      const SubstepLanes& s = path[k];
      if constexpr (kLanesSide) return LoadVelocity(s, first);
      return Broadcast(s.vel_x[index], s.vel_y[index], s.vel_z[index]);
    }
    V Speed(int k, int first) const {
      if constexpr (kLanesSide) return L::Load(path[k].v + first);
      return L::Set1(path[k].v[index]);
    }
  };

  // MatrixGame::FirstEvent of every pair (own lane or own action, opp lane or opp action)
  // at once: exactly one side has its actions as lanes.
  template <class OwnSide, class OppSide>
  static void Pairs(const UavState& own_start, const OwnSide& own, const UavState& opp_start, const OppSide& opp,
                    int substeps, const EventRules& rules, unsigned char* events) {
    const V collision_sq = L::Set1(rules.collision_sq_m2);
    for (int first = 0; first < kLanes; first += kWidth) {
      unsigned char* row = events + first;
      for (int lane = 0; lane < kWidth; ++lane) row[lane] = kLaneNone;
      unsigned open = kAll;
      Point own_before = Broadcast(own_start.x_m, own_start.y_m, own_start.z_m);
      Point opp_before = Broadcast(opp_start.x_m, opp_start.y_m, opp_start.z_m);
      for (int k = 0; k < substeps && open != 0; ++k) {
        const Point own_now = own.Position(k, first), opp_now = opp.Position(k, first);
        if (rules.collisions) {
          const unsigned hit =
              L::LessMask(ClosestApproachSq(own_before, own_now, opp_before, opp_now), collision_sq) & open;
          Set(hit, kLaneCollision, row);
          open &= ~hit;
        }
        const bool decision_instant = k + 1 == substeps;
        if (rules.interceptions && open != 0 && (decision_instant || !rules.at_decisions_only)) {
          const Point own_velocity = own.Velocity(k, first), opp_velocity = opp.Velocity(k, first);
          const V own_speed = own.Speed(k, first), opp_speed = opp.Speed(k, first);
          const unsigned scores = Intercepts(own_now, own_velocity, own_speed, opp_now, opp_velocity, opp_speed,
                                             rules.range_sq_m2, rules.cos_antenna_train_max, rules.cos_aspect_max) &
                                  open;
          Set(scores, kLaneIntercepts, row);
          open &= ~scores;
          const unsigned scored_on = Intercepts(opp_now, opp_velocity, opp_speed, own_now, own_velocity, own_speed,
                                                rules.range_sq_m2, rules.cos_antenna_train_max, rules.cos_aspect_max) &
                                     open;
          Set(scored_on, kLaneIntercepted, row);
          open &= ~scored_on;
        }
        own_before = own_now;
        opp_before = opp_now;
      }
      const double h = rules.collision_horizon_s;
      if (rules.collisions && h > 0.0 && open != 0) {  // the straight-line horizon from the period's end
        const V hv = L::Set1(h);
        const Point ov = own.Velocity(substeps - 1, first), pv = opp.Velocity(substeps - 1, first);
        const Point own_later = {own_before.x + hv * ov.x, own_before.y + hv * ov.y, own_before.z + hv * ov.z};
        const Point opp_later = {opp_before.x + hv * pv.x, opp_before.y + hv * pv.y, opp_before.z + hv * pv.z};
        const unsigned hit =
            L::LessMask(ClosestApproachSq(own_before, own_later, opp_before, opp_later), collision_sq) & open;
        Set(hit, kLaneCollision, row);
      }
    }
  }

  // own action i against every opponent action
  static void Row(const UavState& own_start, const SubstepLanes* own, int i, const UavState& opp_start,
                  const SubstepLanes* opp, int substeps, const EventRules& rules, unsigned char* events) {
    Pairs(own_start, Side<false>{own, i}, opp_start, Side<true>{opp, -1}, substeps, rules, events);
  }

  // every own action against opponent action j
  static void Column(const UavState& own_start, const SubstepLanes* own, const UavState& opp_start,
                     const SubstepLanes* opp, int j, int substeps, const EventRules& rules, unsigned char* events) {
    Pairs(own_start, Side<true>{own, -1}, opp_start, Side<false>{opp, j}, substeps, rules, events);
  }

  // The InterceptionTest of each action of `lanes` against action `index` of `single`
  // (`lanes_intercept`: the lanes are the interceptors, else the targets); bit j for action j.
  static unsigned InterceptsLanes(const SubstepLanes& lanes, const SubstepLanes& single, int index,
                                  bool lanes_intercept, double range_sq_m2, double cos_antenna_train_max,
                                  double cos_aspect_max) {
    const Side<true> many{&lanes, -1};
    const Side<false> one{&single, index};
    unsigned mask = 0;
    for (int first = 0; first < kLanes; first += kWidth) {
      const Point mp = many.Position(0, first), mv = many.Velocity(0, first), op = one.Position(0, first),
                  ov = one.Velocity(0, first);
      const V ms = many.Speed(0, first), os = one.Speed(0, first);
      const unsigned m = lanes_intercept
                             ? Intercepts(mp, mv, ms, op, ov, os, range_sq_m2, cos_antenna_train_max, cos_aspect_max)
                             : Intercepts(op, ov, os, mp, mv, ms, range_sq_m2, cos_antenna_train_max, cos_aspect_max);
      mask |= m << first;
    }
    return mask & ((1u << (kLanes - 1)) - 1u);  // the spare lane is no action
  }
};

}  // namespace wingman::sim::rollout_lanes
