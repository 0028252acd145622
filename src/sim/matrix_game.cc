#include "sim/matrix_game.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include "sim/dynamics.h"
#include "sim/reward.h"

namespace wingman::sim {

double LevellingHeight(const UavState& s, double load, double gravity_mps2) {
  return s.v_mps * s.v_mps / (gravity_mps2 * load) * (1.0 - std::cos(s.gamma_rad));
}

namespace {

// Whether a UAV can still pull out before the floor (or push over before the
// ceiling) from `s` at the matrix game's recovery load: a vertical circle of
// radius v^2 / (g (n - 1)) takes R (1 - cos gamma) of height to level off.
bool Recoverable(const UavState& s, const Model& model) {
  const double n = model.matrix_game.recovery_load;
  if (n <= 1.0 || model.matrix_game.plain) return true;
  const double height_to_level = LevellingHeight(s, n - 1.0, model.flight.gravity_mps2);
  if (s.gamma_rad < 0.0) return s.z_m - height_to_level > model.airspace.altitude_min_m;
  return s.z_m + height_to_level < model.airspace.altitude_max_m;
}

}  // namespace

void ActionRollouts::Compute(const UavState& start, const Model& model) {
  substeps_ = SubstepsPerDecision(model.flight);
  const double dt = model.flight.decision_period_s / substeps_;
  states_.resize(static_cast<std::size_t>(kActionCount) * substeps_);
  start_ = start;
  const AirspaceParams& air = model.airspace;
  for (int a = 0; a < kActionCount; ++a) {
    const HeldControls held = Hold(ActionControls(a));
    UavState s = start;
    bool leaves = false;
    for (int k = 0; k < substeps_; ++k) {
      Rk4Step(s, held, dt, model.flight);
      leaves = leaves || s.z_m <= air.altitude_min_m || s.z_m >= air.altitude_max_m;
      states_[a * substeps_ + k] = s;
    }
    leaves = leaves || !Recoverable(s, model);
    leaves_[a] = leaves ? 1 : 0;
    end_position_m[a] = {s.x_m, s.y_m, s.z_m};
    end_velocity_mps[a] = Velocity(s);
    const double inv_v = 1.0 / s.v_mps;
    end_direction[a] = {end_velocity_mps[a].x * inv_v, end_velocity_mps[a].y * inv_v, end_velocity_mps[a].z * inv_v};
  }
}

MatrixGame::MatrixGame(const Model& model)
    : model_(&model),
      intercepts_(model.interception),
      // two UAVs farther apart than this at the start of a period cannot come
      // within interception range during it, whatever they fly
      prune_distance_m_(std::max(model.interception.range_m, model.airspace.collision_distance_m) +
                        2.0 * model.flight.speed_max_mps *
                            (model.flight.decision_period_s + model.matrix_game.collision_horizon_s) +
                        1.0) {}

bool MatrixGame::MayMeet(const ActionRollouts& own, const ActionRollouts& opp) const {
  const Vec3 p = LineOfSight(own.start(), opp.start());
  return Dot(p, p) < prune_distance_m_ * prune_distance_m_;
}

double MatrixGame::Shaping(const UavState& own_end, const UavState& opp_end) const {
  const MatrixGameParams& p = model_->matrix_game;
  const PursuitTerms t = PursuitShapingTerms(own_end, opp_end, p.d_opt_m, p.d0_m, model_->flight.speed_max_mps);
  return p.w_angle * t.angle + p.w_distance * t.distance + p.w_velocity * t.velocity;
}

namespace {

double Angle(double cosine) { return std::acos(std::clamp(cosine, -1.0, 1.0)); }

}  // namespace

PeriodEvent MatrixGame::FirstEvent(const ActionRollouts& own, int i, const ActionRollouts& opp, int j,
                                   bool interceptions) const {
  const MatrixGameParams& p = model_->matrix_game;
  if (own.LeavesAirspace(i)) return PeriodEvent::kOwnExit;
  if (!MayMeet(own, opp)) return PeriodEvent::kNone;
  const bool collisions = !p.plain;
  const double collision_sq = model_->airspace.collision_distance_m * model_->airspace.collision_distance_m;
  Vec3 own_before = Position(own.start()), opp_before = Position(opp.start());
  for (int k = 0; k < own.substeps(); ++k) {
    const Vec3 own_now = Position(own.At(i, k)), opp_now = Position(opp.At(j, k));
    if (collisions && ClosestApproachSq(own_before, own_now, opp_before, opp_now) < collision_sq)
      return PeriodEvent::kCollision;
    const bool decision_instant = k + 1 == own.substeps();
    if (interceptions && (decision_instant || !model_->interception.at_decisions_only)) {
      if (intercepts_(own.At(i, k), opp.At(j, k))) return PeriodEvent::kIntercepts;
      if (intercepts_(opp.At(j, k), own.At(i, k))) return PeriodEvent::kIntercepted;
    }
    own_before = own_now;
    opp_before = opp_now;
  }
  const double h = p.collision_horizon_s;
  if (collisions && h > 0.0) {
    const Vec3& ov = own.end_velocity_mps[i];
    const Vec3& pv = opp.end_velocity_mps[j];
    const Vec3 own_later = {own_before.x + h * ov.x, own_before.y + h * ov.y, own_before.z + h * ov.z};
    const Vec3 opp_later = {opp_before.x + h * pv.x, opp_before.y + h * pv.y, opp_before.z + h * pv.z};
    if (ClosestApproachSq(own_before, own_later, opp_before, opp_later) < collision_sq) return PeriodEvent::kCollision;
  }
  return PeriodEvent::kNone;
}

double MatrixGame::Payoff(const ActionRollouts& own, int i, const ActionRollouts& opp, int j) const {
  const MatrixGameParams& p = model_->matrix_game;
  switch (FirstEvent(own, i, opp, j)) {
    case PeriodEvent::kOwnExit:
      return p.out_of_bounds_payoff;
    case PeriodEvent::kCollision:
      return p.collision_payoff;
    case PeriodEvent::kIntercepts:
      return p.interception_payoff;
    case PeriodEvent::kIntercepted:
      return -p.interception_payoff;
    case PeriodEvent::kNone:
      break;
  }
  // the pursuit shaping from the pre-computed end kinematics (same terms as
  // PursuitShapingTerms, without re-deriving velocities 225 times)
  const Vec3& a = own.end_position_m[i];
  const Vec3& b = opp.end_position_m[j];
  const Vec3 los = {b.x - a.x, b.y - a.y, b.z - a.z};
  const double d = std::sqrt(Dot(los, los));
  double antenna_train = std::numbers::pi / 2.0, aspect = std::numbers::pi / 2.0, closing = 0.0;
  if (d > 0.0) {
    antenna_train = Angle(Dot(own.end_direction[i], los) / d);
    aspect = Angle(Dot(opp.end_direction[j], los) / d);
    closing = Dot(own.end_velocity_mps[i], los) / d;
  }
  const double r_angle = 1.0 - (antenna_train + aspect) / (2.0 * std::numbers::pi);
  const double r_distance = std::exp(-std::abs(d - p.d_opt_m) / p.d0_m);
  const double r_velocity = closing / model_->flight.speed_max_mps;
  return p.w_angle * r_angle + p.w_distance * r_distance + p.w_velocity * r_velocity;
}

PayoffMatrix MatrixGame::Matrix(const ActionRollouts& own, const ActionRollouts& opp) const {
  PayoffMatrix g;
  for (int i = 0; i < kActionCount; ++i)
    for (int j = 0; j < kActionCount; ++j) g[i][j] = Payoff(own, i, opp, j);
  return g;
}

Scores MatrixGame::Score(const ActionRollouts& own, std::span<const ActionRollouts* const> opponents) const {
  Scores scores{};
  for (const ActionRollouts* opp : opponents) {
    for (int i = 0; i < kActionCount; ++i) {
      double row_min = std::numeric_limits<double>::infinity();
      for (int j = 0; j < kActionCount; ++j) row_min = std::min(row_min, Payoff(own, i, *opp, j));
      scores[i] += row_min;
    }
  }
  return scores;
}

int BestAction(const Scores& scores) {
  int best = 0;
  for (int i = 1; i < kActionCount; ++i)
    if (scores[i] > scores[best]) best = i;
  return best;
}

void MatrixGamePolicy::ComputeRollouts(const Engagement& e) {
  if (game_model_ != &e.model()) {
    game_ = std::make_unique<MatrixGame>(e.model());
    game_model_ = &e.model();
  }
  rollouts_.resize(e.uav_count());
  for (int id = 0; id < e.uav_count(); ++id)
    if (e.uav(id).alive) rollouts_[id].Compute(e.uav(id).state, e.model());
}

void LiveOpponentRollouts(const Engagement& e, int id, std::span<const ActionRollouts> rollouts,
                          std::vector<const ActionRollouts*>& out) {
  out.clear();
  for (int k = 0; k < e.uav_count(); ++k)
    if (e.uav(k).alive && e.uav(k).team != e.uav(id).team) out.push_back(&rollouts[k]);
}

int MatrixGamePolicy::ChooseWithRollouts(const Engagement& e, int id) {
  LiveOpponentRollouts(e, id, rollouts_, opponents_);
  if (opponents_.empty()) {
    last_scores_ = {};
    return ActionIndex(Direction::kStraight, Throttle::kHold);
  }
  last_scores_ = game_->Score(rollouts_[id], opponents_);
  return BestAction(last_scores_);
}

int MatrixGamePolicy::ChooseAction(const Engagement& e, int id) {
  ComputeRollouts(e);
  return ChooseWithRollouts(e, id);
}

void MatrixGamePolicy::Decide(const Engagement& e, Team team, std::span<Controls> controls) {
  ComputeRollouts(e);
  for (int id = 0; id < e.uav_count(); ++id) {
    if (e.uav(id).team != team || !e.uav(id).alive) continue;
    controls[id] = ActionControls(ChooseWithRollouts(e, id));
  }
}

}  // namespace wingman::sim
