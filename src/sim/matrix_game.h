// The blue team's multi-UAV matrix game (paper III-B).
//
// At each decision, a deciding UAV builds for every live opponent k a 15 x 15
// payoff matrix G^k, G^k_ij = its payoff after one decision period in which it
// flies action i and opponent k flies action j; Score_i = sum_k min_j G^k_ij,
// and it flies argmax_i Score_i (the lowest i on ties). Within one period the
// two futures are independent, so each matrix needs 15 + 15 one-step rollouts,
// not 15 x 15 joint simulations; a rollout keeps every substep so that a
// predicted interception is judged on the same substeps as the engagement.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <vector>

#include "sim/actions.h"
#include "sim/geometry.h"
#include "sim/model.h"
#include "sim/policy.h"
#include "sim/rollout_kernels.h"

namespace wingman::sim {

/// The height a UAV climbs (or sinks) while levelling off from pitch gamma on a
/// vertical circle of radius v^2 / (g load): R (1 - cos gamma).
double LevellingHeight(const UavState& state, double load, double gravity_mps2);
/// The same with cos gamma known.
double LevellingHeight(const UavState& state, double cos_gamma, double load, double gravity_mps2);

/// One UAV's future under each of the 15 actions: its state after every substep.
class ActionRollouts {
 public:
  /// Flies each action for one decision period from `start`, with the process's
  /// rollout kernel unless told another (sim/rollout_kernels.h).
  void Compute(const UavState& start, const Model& model, SimdKernel kernel = ActiveRolloutKernel());
  const UavState& At(int action, int substep) const { return states_[action * substeps_ + substep]; }
  const UavState& End(int action) const { return At(action, substeps_ - 1); }
  /// The velocity at At(action, substep), computed with the rollouts (Velocity's to
  /// the bit with the scalar kernel, within libmvec's rounding with a SIMD one).
  Vec3 VelocityAt(int action, int substep) const {
    const SubstepLanes& s = lanes_[substep];
    return {s.vel_x[action], s.vel_y[action], s.vel_z[action]};
  }
  Vec3 EndVelocity(int action) const { return VelocityAt(action, substeps_ - 1); }
  /// cos of End(action)'s pitch, computed with the rollouts (as VelocityAt).
  double EndCosPitch(int action) const { return end_cos_pitch_[action]; }
  /// Every action's position, velocity and speed by substep, as SIMD lanes.
  std::span<const SubstepLanes> lanes() const { return lanes_; }
  int substeps() const { return substeps_; }
  /// Start-of-period state (for pruning interception checks).
  const UavState& start() const { return start_; }
  /// True when action `a` leaves the airspace at some substep, or ends the
  /// period where it can no longer pull out in time (MatrixGameParams::recovery_load).
  bool LeavesAirspace(int a) const { return leaves_[a] != 0; }

  /// End-of-period kinematics by action, pre-computed once for the payoffs.
  const EndLanes& ends() const { return ends_; }

 private:
  EndLanes ends_{};
  std::vector<UavState> states_;
  std::vector<SubstepLanes> lanes_;
  alignas(64) double end_cos_pitch_[kLanes]{};
  std::array<std::uint8_t, kActionCount> leaves_{};
  UavState start_;
  int substeps_ = 0;
};

using Scores = std::array<double, kActionCount>;

/// What a one-step rollout pair shows first, in the payoff's order of precedence.
enum class PeriodEvent {
  kNone,         // nothing: the shaping decides
  kOwnExit,      // the deciding UAV leaves the airspace (or can no longer pull out)
  kCollision,    // with the opponent, within the period or on the straight-line horizon
  kIntercepts,   // the deciding UAV intercepts the opponent
  kIntercepted,  // the opponent intercepts the deciding UAV
};
using PayoffMatrix = std::array<std::array<double, kActionCount>, kActionCount>;

/// The matrix-game payoff machinery for one model.
class MatrixGame {
 public:
  explicit MatrixGame(const Model& model);

  /// G_ij for the deciding UAV's rollouts `own` against opponent rollouts `opp`:
  /// out_of_bounds_payoff if own leaves the airspace; else, at the first substep
  /// where something happens, collision_payoff for a collision,
  /// +interception_payoff if own intercepts, -it if intercepted; else the
  /// pursuit shaping w1 r_p + w2 r_d + w3 r_v at the end of the period.
  double Payoff(const ActionRollouts& own, int i, const ActionRollouts& opp, int j) const;
  /// The first thing that happens when own flies i and opp flies j (the payoff's
  /// precedence). With `interceptions` false (a teammate), only exits and collisions.
  PeriodEvent FirstEvent(const ActionRollouts& own, int i, const ActionRollouts& opp, int j,
                         bool interceptions = true) const;
  /// FirstEvent of own action i against every opponent action (events[j], j < 15) at
  /// once: a SIMD row (sim/rollout_kernels.h's FirstEventRow, to FirstEvent's bits)
  /// with the process's rollout kernel, FirstEvent pair by pair with the scalar one.
  void FirstEvents(const ActionRollouts& own, int i, const ActionRollouts& opp, std::span<PeriodEvent> events,
                   bool interceptions = true) const;
  /// FirstEvent of every own action against opponent action j (events[i], i < 15), as
  /// FirstEvents runs it (sim/rollout_kernels.h's FirstEventColumn).
  void FirstEventsAgainst(const ActionRollouts& own, const ActionRollouts& opp, int j, std::span<PeriodEvent> events,
                          bool interceptions = true) const;
  PayoffMatrix Matrix(const ActionRollouts& own, const ActionRollouts& opp) const;
  /// Score_i = sum over opponents of min_j G_ij (the shaping a row at a time with the
  /// process's rollout kernel: Payoff's to the bit with the scalar one, within
  /// libmvec's rounding with a SIMD one).
  Scores Score(const ActionRollouts& own, std::span<const ActionRollouts* const> opponents) const;
  /// The payoff of two given end states with no interception in between
  /// (the shaping alone); what Payoff uses at the end of the period.
  double Shaping(const UavState& own_end, const UavState& opp_end) const;

 private:
  bool MayMeet(const ActionRollouts& own, const ActionRollouts& opp) const;
  // the payoff an event fixes (kNone: none, the shaping decides)
  double EventPayoff(PeriodEvent event) const;
  const Model* model_;
  ShapingWeights weights_;
  InterceptionTest intercepts_;
  double prune_distance_m_;
  EventRules rules_;  // FirstEventRow's, with interceptions
};

/// argmax over i, lowest index on ties.
int BestAction(const Scores& scores);

/// Fills `out` with the rollouts (`rollouts`, by UAV id) of every live opponent of UAV
/// `id`: what MatrixGame::Score takes for that UAV's decision.
void LiveOpponentRollouts(const Engagement& engagement, int id, std::span<const ActionRollouts> rollouts,
                          std::vector<const ActionRollouts*>& out);

/// A team flown by the matrix game (usually blue; red can fly it too).
class MatrixGamePolicy final : public Policy {
 public:
  std::string Name() const override { return "matrix"; }
  void Decide(const Engagement& engagement, Team team, std::span<Controls> controls) override;
  /// The action the matrix game picks for UAV `id` now (computes rollouts).
  int ChooseAction(const Engagement& engagement, int id);
  /// The scores behind the last ChooseAction / Decide for UAV `id`.
  const Scores& last_scores() const { return last_scores_; }

 private:
  void ComputeRollouts(const Engagement& engagement);
  int ChooseWithRollouts(const Engagement& engagement, int id);
  std::vector<ActionRollouts> rollouts_;  // by UAV id
  std::vector<const ActionRollouts*> opponents_;
  std::unique_ptr<MatrixGame> game_;
  const Model* game_model_ = nullptr;
  Scores last_scores_{};
};

}  // namespace wingman::sim
