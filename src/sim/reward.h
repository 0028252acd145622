// The pursuit and bait rewards (paper IV-C) as pure functions of a pair's
// geometry and of what happened to the UAV during the decision period.
#pragma once

#include "sim/events.h"
#include "sim/model.h"
#include "sim/types.h"

namespace wingman::sim {

/// A red UAV's task (paper IV-C): intercept its target, or lure it.
enum class Role { kPursuit, kBait };

/// The three dense pursuit terms, each in [-1, 1] (r_v) or [0, 1].
struct PursuitTerms {
  double angle = 0.0;     // r_p = 1 - (alpha_U + alpha_T) / (2 pi)
  double distance = 0.0;  // r_d = exp(-|d - d_opt| / d0)
  double velocity = 0.0;  // r_v = v_U . P / (V_max |P|)
};

PursuitTerms PursuitShapingTerms(const UavState& uav, const UavState& target, double d_opt_m, double d0_m,
                                 double v_max_mps);

/// w1 r_p + w2 r_d + w3 r_v.
double PursuitShaping(const UavState& uav, const UavState& target, const PursuitRewardParams& params, double v_max_mps);

/// Pursuit reward for one decision (paper eq. 13).
double PursuitReward(const UavState& uav, const UavState& target, Fate fate, const PursuitRewardParams& params,
                     double v_max_mps);

/// What crowding a teammate costs a pursuer for one decision: params.teammate_penalty x
/// (1 - d / params.teammate_clearance_m), d the nearest a live teammate comes (now, or within
/// params.teammate_horizon_s flying straight); 0 beyond the clearance or with it 0 (the paper).
/// Subtracted from the dense reward only.
double TeammateCrowdingCost(double nearest_teammate_m, const PursuitRewardParams& params);

/// The two dense bait terms: r_p = 2 exp(-|alpha_T - alpha_opt| / alpha0) - 1 in
/// [-1, 1] and r_d = exp(-|d - d_opt| / d0) in [0, 1].
struct BaitTerms {
  double angle = 0.0;
  double distance = 0.0;
  bool in_cone = false;  // closer than the interception range, tail towards the target
};

BaitTerms BaitShapingTerms(const UavState& uav, const UavState& target, const BaitRewardParams& params,
                           double interception_range_m);

/// Bait reward for one decision (paper eq. 16). A bait that intercepts gets the
/// dense shaping: the paper gives it no r_final for scoring. The dense part
/// loses params.cone_penalty inside the target's interception zone.
double BaitReward(const UavState& uav, const UavState& target, Fate fate, const BaitRewardParams& params,
                  double interception_range_m);

}  // namespace wingman::sim
