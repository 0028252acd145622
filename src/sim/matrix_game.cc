#include "sim/matrix_game.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include "sim/dynamics.h"
#include "sim/reward.h"

namespace wingman::sim {

double LevellingHeight(const UavState& s, double cos_gamma, double load, double gravity_mps2) {
  return s.v_mps * s.v_mps / (gravity_mps2 * load) * (1.0 - cos_gamma);
}

double LevellingHeight(const UavState& s, double load, double gravity_mps2) {
  return LevellingHeight(s, std::cos(s.gamma_rad), load, gravity_mps2);
}

namespace {

// Whether a UAV can still pull out before the floor (or push over before the
// ceiling) from `s` at the matrix game's recovery load: a vertical circle of
// radius v^2 / (g (n - 1)) takes R (1 - cos gamma) of height to level off.
bool Recoverable(const UavState& s, double cos_gamma, const Model& model) {
  const double n = model.matrix_game.recovery_load;
  if (n <= 1.0 || model.matrix_game.plain) return true;
  const double height_to_level = LevellingHeight(s, cos_gamma, n - 1.0, model.flight.gravity_mps2);
  if (s.gamma_rad < 0.0) return s.z_m - height_to_level > model.airspace.altitude_min_m;
  return s.z_m + height_to_level < model.airspace.altitude_max_m;
}

}  // namespace

void ActionRollouts::Compute(const UavState& start, const Model& model, SimdKernel kernel) {
  substeps_ = SubstepsPerDecision(model.flight);
  const double dt = model.flight.decision_period_s / substeps_;
  states_.resize(static_cast<std::size_t>(kActionCount) * substeps_);
  lanes_.resize(static_cast<std::size_t>(substeps_));
  start_ = start;
  RolloutActions(start, model.flight, substeps_, dt, states_, lanes_, end_cos_pitch_, kernel);
  const AirspaceParams& air = model.airspace;
  for (int a = 0; a < kActionCount; ++a) {
    bool leaves = false;
    for (int k = 0; k < substeps_; ++k) {
      const double z = states_[a * substeps_ + k].z_m;
      leaves = leaves || z <= air.altitude_min_m || z >= air.altitude_max_m;
    }
    const UavState& s = End(a);
    leaves = leaves || !Recoverable(s, end_cos_pitch_[a], model);
    leaves_[a] = leaves ? 1 : 0;
    const Vec3 velocity = EndVelocity(a);
    const double inv_v = 1.0 / s.v_mps;
    ends_.x[a] = s.x_m;
    ends_.y[a] = s.y_m;
    ends_.z[a] = s.z_m;
    ends_.vel_x[a] = velocity.x;
    ends_.vel_y[a] = velocity.y;
    ends_.vel_z[a] = velocity.z;
    ends_.dir_x[a] = velocity.x * inv_v;
    ends_.dir_y[a] = velocity.y * inv_v;
    ends_.dir_z[a] = velocity.z * inv_v;
  }
  for (double* lanes :
       {ends_.x, ends_.y, ends_.z, ends_.dir_x, ends_.dir_y, ends_.dir_z, ends_.vel_x, ends_.vel_y, ends_.vel_z})
    lanes[kLanes - 1] = lanes[0];  // the spare lane
}

MatrixGame::MatrixGame(const Model& model)
    : model_(&model),
      weights_{model.matrix_game.w_angle, model.matrix_game.w_distance, model.matrix_game.w_velocity,
               model.matrix_game.d_opt_m, model.matrix_game.d0_m,       model.flight.speed_max_mps},
      intercepts_(model.interception),
      // two UAVs farther apart than this at the start of a period cannot come
      // within interception range during it, whatever they fly
      prune_distance_m_(std::max(model.interception.range_m, model.airspace.collision_distance_m) +
                        2.0 * model.flight.speed_max_mps *
                            (model.flight.decision_period_s + model.matrix_game.collision_horizon_s) +
                        1.0),
      rules_{!model.matrix_game.plain,
             true,
             model.interception.at_decisions_only,
             model.airspace.collision_distance_m * model.airspace.collision_distance_m,
             model.matrix_game.collision_horizon_s,
             intercepts_.range_sq_m2,
             intercepts_.cos_antenna_train_max,
             intercepts_.cos_aspect_max} {}

bool MatrixGame::MayMeet(const ActionRollouts& own, const ActionRollouts& opp) const {
  const Vec3 p = LineOfSight(own.start(), opp.start());
  return Dot(p, p) < prune_distance_m_ * prune_distance_m_;
}

double MatrixGame::Shaping(const UavState& own_end, const UavState& opp_end) const {
  const MatrixGameParams& p = model_->matrix_game;
  const PursuitTerms t = PursuitShapingTerms(own_end, opp_end, p.d_opt_m, p.d0_m, model_->flight.speed_max_mps);
  return p.w_angle * t.angle + p.w_distance * t.distance + p.w_velocity * t.velocity;
}

PeriodEvent MatrixGame::FirstEvent(const ActionRollouts& own, int i, const ActionRollouts& opp, int j,
                                   bool interceptions) const {
  // the rules the SIMD rows read too (rules_, fixed at construction)
  if (own.LeavesAirspace(i)) return PeriodEvent::kOwnExit;
  if (!MayMeet(own, opp)) return PeriodEvent::kNone;
  const bool collisions = rules_.collisions;
  const double collision_sq = rules_.collision_sq_m2;
  Vec3 own_before = Position(own.start()), opp_before = Position(opp.start());
  for (int k = 0; k < own.substeps(); ++k) {
    const Vec3 own_now = Position(own.At(i, k)), opp_now = Position(opp.At(j, k));
    if (collisions && ClosestApproachSq(own_before, own_now, opp_before, opp_now) < collision_sq)
      return PeriodEvent::kCollision;
    const bool decision_instant = k + 1 == own.substeps();
    if (interceptions && (decision_instant || !rules_.at_decisions_only)) {
      const UavState &own_state = own.At(i, k), &opp_state = opp.At(j, k);
      const Vec3 own_velocity = own.VelocityAt(i, k), opp_velocity = opp.VelocityAt(j, k);
      if (intercepts_(own_state, own_velocity, opp_state, opp_velocity)) return PeriodEvent::kIntercepts;
      if (intercepts_(opp_state, opp_velocity, own_state, own_velocity)) return PeriodEvent::kIntercepted;
    }
    own_before = own_now;
    opp_before = opp_now;
  }
  const double h = rules_.collision_horizon_s;
  if (collisions && h > 0.0) {
    const Vec3 ov = own.EndVelocity(i);
    const Vec3 pv = opp.EndVelocity(j);
    const Vec3 own_later = {own_before.x + h * ov.x, own_before.y + h * ov.y, own_before.z + h * ov.z};
    const Vec3 opp_later = {opp_before.x + h * pv.x, opp_before.y + h * pv.y, opp_before.z + h * pv.z};
    if (ClosestApproachSq(own_before, own_later, opp_before, opp_later) < collision_sq) return PeriodEvent::kCollision;
  }
  return PeriodEvent::kNone;
}

namespace {

constexpr PeriodEvent kPeriodEventByLane[] = {PeriodEvent::kNone, PeriodEvent::kCollision, PeriodEvent::kIntercepts,
                                              PeriodEvent::kIntercepted};

}  // namespace

void MatrixGame::FirstEvents(const ActionRollouts& own, int i, const ActionRollouts& opp, std::span<PeriodEvent> events,
                             bool interceptions) const {
  if (own.LeavesAirspace(i) || !MayMeet(own, opp)) {
    std::fill_n(events.begin(), kActionCount, own.LeavesAirspace(i) ? PeriodEvent::kOwnExit : PeriodEvent::kNone);
    return;
  }
  const SimdKernel kernel = ActiveRolloutKernel();
  if (kernel == SimdKernel::kScalar) {
    for (int j = 0; j < kActionCount; ++j) events[j] = FirstEvent(own, i, opp, j, interceptions);
    return;
  }
  std::array<LaneEvent, kLanes> row;
  EventRules rules = rules_;
  rules.interceptions = interceptions;
  FirstEventRow(own.start(), own.lanes(), i, opp.start(), opp.lanes(), rules, row, kernel);
  for (int j = 0; j < kActionCount; ++j) events[j] = kPeriodEventByLane[row[j]];
}

void MatrixGame::FirstEventsAgainst(const ActionRollouts& own, const ActionRollouts& opp, int j,
                                    std::span<PeriodEvent> events, bool interceptions) const {
  const SimdKernel kernel = ActiveRolloutKernel();
  if (kernel == SimdKernel::kScalar || !MayMeet(own, opp)) {
    for (int i = 0; i < kActionCount; ++i) events[i] = FirstEvent(own, i, opp, j, interceptions);
    return;
  }
  std::array<LaneEvent, kLanes> column;
  EventRules rules = rules_;
  rules.interceptions = interceptions;
  FirstEventColumn(own.start(), own.lanes(), opp.start(), opp.lanes(), j, rules, column, kernel);
  for (int i = 0; i < kActionCount; ++i)
    events[i] = own.LeavesAirspace(i) ? PeriodEvent::kOwnExit : kPeriodEventByLane[column[i]];
}

double MatrixGame::Payoff(const ActionRollouts& own, int i, const ActionRollouts& opp, int j) const {
  const PeriodEvent event = FirstEvent(own, i, opp, j);
  if (event != PeriodEvent::kNone) return EventPayoff(event);
  // the pursuit shaping from the pre-computed end kinematics (same terms as
  // PursuitShapingTerms, without re-deriving velocities 225 times)
  return PursuitShapingPayoff(own.ends(), i, opp.ends(), j, weights_);
}

PayoffMatrix MatrixGame::Matrix(const ActionRollouts& own, const ActionRollouts& opp) const {
  PayoffMatrix g;
  for (int i = 0; i < kActionCount; ++i)
    for (int j = 0; j < kActionCount; ++j) g[i][j] = Payoff(own, i, opp, j);
  return g;
}

double MatrixGame::EventPayoff(PeriodEvent event) const {
  const MatrixGameParams& p = model_->matrix_game;
  switch (event) {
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
  return 0.0;
}

Scores MatrixGame::Score(const ActionRollouts& own, std::span<const ActionRollouts* const> opponents) const {
  // Payoff's entries, row by row: the shaping of a whole row at once (PursuitShapingRow,
  // the opponent's actions as SIMD lanes), then the events where the two may meet
  const SimdKernel kernel = ActiveRolloutKernel();
  Scores scores{};
  double row[kLanes];
  PeriodEvent events[kLanes];
  for (const ActionRollouts* opp : opponents) {
    const bool may_meet = MayMeet(own, *opp);
    for (int i = 0; i < kActionCount; ++i) {
      if (own.LeavesAirspace(i)) {  // every entry of the row
        scores[i] += model_->matrix_game.out_of_bounds_payoff;
        continue;
      }
      PursuitShapingRow(own.ends(), i, opp->ends(), weights_, row, kernel);
      if (may_meet) FirstEvents(own, i, *opp, events);
      double row_min = std::numeric_limits<double>::infinity();
      for (int j = 0; j < kActionCount; ++j) {
        const PeriodEvent event = may_meet ? events[j] : PeriodEvent::kNone;
        row_min = std::min(row_min, event == PeriodEvent::kNone ? row[j] : EventPayoff(event));
      }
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
