// The static description of an engagement model: every constant the simulator,
// the observation, the rewards, the matrix game and the scripted targets use.
// Shared read-only by every environment (MuJoCo's mjModel, here a plain struct).
// Defaults are the paper's values where it gives one and BRIEF.md's otherwise;
// docs/MODEL.md lists each with its reason.
#pragma once

#include <cstdint>
#include <numbers>

namespace wingman::sim {

inline constexpr double kDegToRad = std::numbers::pi / 180.0;

struct FlightParams {
  double gravity_mps2 = 9.81;
  double substep_s = 0.1;                     // RK4 step; interception is judged after each
  double decision_period_s = 1.0;             // controls are held this long
  double speed_min_mps = 100.0;               // clamped
  double speed_max_mps = 300.0;               // clamped; also V_max of the velocity reward
  double pitch_limit_rad = 80.0 * kDegToRad;  // |gamma| clamp; psi-dot is singular at 90 deg
};

struct AirspaceParams {
  double altitude_min_m = 1000.0;  // leaving (z <= min or z >= max) destroys the UAV
  double altitude_max_m = 13000.0;
  double collision_distance_m = 50.0;  // any two live UAVs closer than this are both destroyed
};

struct InterceptionParams {
  double antenna_train_max_rad = 5.0 * kDegToRad;  // alpha_U < this
  double aspect_max_rad = 90.0 * kDegToRad;        // alpha_T < this
  double range_m = 800.0;                          // d < this
  // true: judged only at decision instants (the literal paper), not after every substep
  bool at_decisions_only = false;
};

/// How an engagement's end is scored.
struct OutcomeParams {
  // true: a side wins only when every opponent was intercepted; an opponent lost to a
  // collision or an airspace exit counts for neither side (the literal paper)
  bool interceptions_only = false;
};

struct InitParams {
  double red_altitude_m = 7000.0;  // red UAV 0 sits at (0, 0, this)
  double red_spacing_m = 1000.0;   // red i > 0 abreast at x = +s, -s, +2s, -2s, ...
  double box_x_m = 20000.0;        // blue spawn box, centred on red UAV 0
  double box_y_m = 20000.0;
  double box_z_m = 6000.0;
  double vacuum_x_m = 4000.0;  // no blue spawns inside this central box
  double vacuum_y_m = 4000.0;
  double vacuum_z_m = 6000.0;
  double speed_mps = 200.0;
  double min_separation_m = 200.0;  // blue draws closer than this to another UAV are redrawn
};

/// Pursuit reward (paper eq. 11-13) with the unstated constants chosen here.
struct PursuitRewardParams {
  double w_angle = 0.4;
  double w_distance = 0.3;
  double w_velocity = 0.3;
  double d_opt_m = 800.0;
  double d0_m = 2000.0;
  // r_final must outweigh the discounted stream of dense reward the episode's end
  // gives up (about 1 / (1 - gamma) = 20 at gamma 0.95), or trailing the target
  // forever pays better than intercepting it (docs/MODEL.md).
  double r_intercept = 30.0;     // r_final when this UAV intercepts its target
  double r_intercepted = -30.0;  // r_final when this UAV is intercepted
  double r_punish = -30.0;       // collision or leaving the airspace
  // beyond the paper: while flying, the UAV loses teammate_penalty x (1 - d / teammate_clearance_m)
  // where d < teammate_clearance_m is the nearest a live teammate comes within the next
  // teammate_horizon_s, both flying straight (0 s: the distance now), so that a team learns to
  // keep apart before it collides (docs/experiments/shield-teacher.md, the tenth turn); 0 m: the paper
  double teammate_clearance_m = 0.0;
  double teammate_penalty = 1.0;
  double teammate_horizon_s = 0.0;
};

/// Bait reward (paper eq. 14-16).
struct BaitRewardParams {
  double w_angle = 0.5;
  double w_distance = 0.5;
  double alpha_opt_rad = 180.0 * kDegToRad;  // target's aspect angle the bait seeks
  double alpha0_rad = 30.0 * kDegToRad;
  double d_opt_m = 1500.0;
  double d0_m = 2000.0;
  double r_intercepted = -30.0;
  double r_punish = -30.0;
  // beyond the paper: subtracted from the dense reward while the bait is inside its
  // target's interception zone (closer than interception.range_m with its tail
  // towards the target, alpha_U > 90 deg), so that it lures from outside it
  double cone_penalty = 0.0;
};

/// Payoff of the blue team's matrix game (paper III-B): the pursuit shaping seen
/// from blue, plus terminal values for a predicted interception either way.
struct MatrixGameParams {
  double w_angle = 0.4;
  double w_distance = 0.3;
  double w_velocity = 0.3;
  double d_opt_m = 800.0;
  double d0_m = 2000.0;
  double interception_payoff = 2.0;    // +this if blue intercepts, -this if intercepted
  double out_of_bounds_payoff = -2.0;  // blue's own predicted exit from the airspace
  double collision_payoff = -2.0;      // a predicted collision with the opponent
  // Collisions are also predicted this long past the period, flying straight on:
  // a 1 s look-ahead sees a head-on merge too late to dodge 50 m at 500 m/s.
  double collision_horizon_s = 3.0;
  // An action also counts as leaving the airspace when, at the end of the period,
  // pulling out at this load (g) could no longer keep the UAV inside: the
  // one-step look-ahead alone dives into the floor. 0 disables the margin.
  double recovery_load = 5.0;
  // true: the plain one-step game of the paper: no collision prediction (within the
  // period or past it) and no recovery margin; only the period's own airspace exit stays
  bool plain = false;
};

/// The safety shield of model-flown policies (`+shield` specs; beyond the paper).
struct ShieldParams {
  // 1: an action is unsafe when some opponent action ends the period with this UAV
  // intercepted or collided; 2: also when, after some opponent action, every own
  // action of the next period can end so
  std::int64_t depth = 2;
  // also avoid colliding with teammates that decided earlier (lower ids first)
  bool teammates = true;
  // a margin past the look-ahead: ending its last period inside an opponent's widened
  // interception zone (this range, this antenna train angle, the same aspect) is a
  // threat too; 0 disables it
  double margin_range_m = 2000.0;  // chosen on validation seeds (docs/MODEL.md §18)
  double margin_antenna_train_rad = 45.0 * kDegToRad;
  // when no action is safe: true ranks the least threatened actions by the matrix
  // game's scores against every live opponent (the blue team's own minimax), false
  // by the policy's preference
  bool matrix_game_when_unsafe = true;  // chosen on validation seeds with the margin (docs/MODEL.md §18)
  // the airspace's own margin: an action whose end state cannot level off (pulling up at
  // the climb load, pushing over at the dive load, both from the action table) at least
  // this far inside the floor and the ceiling counts as leaving the airspace; 0 disables it
  double airspace_margin_m = 300.0;  // chosen on validation seeds (docs/MODEL.md §18)
};

/// How roles and targets are re-allocated (src/team/allocation.h): by the model-flown
/// team policies and in the multi-UAV training.
struct AllocationParams {
  // re-allocate every this many decisions (and after every removal); the paper's 10
  std::int64_t period_decisions = 10;
  // team-extend: where two or more reds fight one blue slowly and closely (the blue and every
  // red on it below this speed, the reds within this distance of it), seen so at an
  // allocation at least extend_after_s ago and still so, the red the blue's nose is furthest
  // from, once at least this far off (the blue's antenna train angle on it), leaves the
  // fight until it is this far from that blue or has been out this long
  double extend_after_s = 0.0;      // chosen on validation seeds (docs/MODEL.md §18)
  double extend_speed_mps = 200.0;  // chosen on validation seeds
  double extend_fight_range_m = 1500.0;
  double extend_leave_rad = 90.0 * kDegToRad;
  double extend_range_m = 3000.0;
  double extend_max_s = 20.0;
};

struct ScriptedParams {
  double circle_radius_min_m = 830.0;  // circling target: radius uniform in [min, max]
  double circle_radius_max_m = 3000.0;
  double random_hold_s = 5.0;  // random target: re-draws its manoeuvre this often
};

/// Everything static about an engagement.
struct Model {
  FlightParams flight;
  AirspaceParams airspace;
  InterceptionParams interception;
  OutcomeParams outcome;
  InitParams init;
  PursuitRewardParams pursuit;
  BaitRewardParams bait;
  MatrixGameParams matrix_game;
  ShieldParams shield;
  AllocationParams allocation;
  ScriptedParams scripted;
};

}  // namespace wingman::sim
