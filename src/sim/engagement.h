// One engagement: N red vs M blue UAVs, stepped one decision period at a time.
//
// The step pipeline, in this order (the policies decide before Step is called):
//   1. hold each live UAV's controls for the decision period;
//   2. for each substep: RK4-integrate every live UAV, then judge the new state —
//      interceptions (every live red/blue pair, both ways), collisions (every live
//      pair, swept over the substep), airspace exits — all on the same state, then remove every UAV judged
//      destroyed at once, then settle the outcome;
//   3. record (when a Recording is attached).
// A non-finite state or control ends the engagement as a standoff with
// numerical_fault() set; Step never throws.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "sim/events.h"
#include "sim/geometry.h"
#include "sim/model.h"
#include "sim/recording.h"
#include "sim/scenario.h"
#include "sim/types.h"

namespace wingman::sim {

/// A UAV as the engagement sees it: the hot state plus its bookkeeping.
struct Uav {
  UavState state;
  Controls controls;  // held since the last decision
  Team team = Team::kRed;
  int team_index = 0;  // red0, red1, ... / blue0, ...
  bool alive = true;
};

/// The longest engagement any command flies, s: bounds the recording (36 000
/// decisions of up to 32 UAVs) and the time an episode can take.
inline constexpr double kMaxTimeLimitS = 3600.0;

class Engagement {
 public:
  /// A fresh engagement with the paper's initialisation drawn from `seed`.
  Engagement(const Model& model, const Scenario& scenario, double time_limit_s, std::uint64_t seed,
             Recording* recording = nullptr);
  /// An engagement from given starts (reds first, then blues).
  Engagement(const Model& model, const Scenario& scenario, double time_limit_s, std::vector<UavState> starts,
             Recording* recording = nullptr);

  /// Advances one decision period; controls[i] is held by UAV i (ignored if removed).
  void Step(std::span<const Controls> controls);

  const Model& model() const { return *model_; }
  const Scenario& scenario() const { return scenario_; }
  double time_s() const { return time_s_; }
  double time_limit_s() const { return time_limit_s_; }
  const std::vector<Uav>& uavs() const { return uavs_; }
  const Uav& uav(int id) const { return uavs_[id]; }
  int uav_count() const { return static_cast<int>(uavs_.size()); }
  int AliveCount(Team team) const;
  std::string UavName(int id) const;
  /// Ids of the UAVs of `team` (alive or not), in order.
  std::vector<int> TeamIds(Team team) const;

  Outcome outcome() const { return outcome_; }
  bool done() const { return outcome_ != Outcome::kOngoing; }
  const std::vector<Event>& events() const { return events_; }
  /// The events of the most recent Step.
  std::span<const Event> LastStepEvents() const;
  bool numerical_fault() const { return !fault_.empty(); }
  const std::string& fault_message() const { return fault_; }
  int decisions() const { return decisions_; }

 private:
  void Judge(bool decision_instant);
  void Settle();
  void Fault(std::string message);
  void RecordFrame(bool decision);

  const Model* model_;
  Scenario scenario_;
  double time_limit_s_;
  InterceptionTest intercepts_;
  int substeps_;
  double dt_s_;
  std::vector<Uav> uavs_;
  std::vector<Vec3> previous_position_m_;  // at the last substep, for swept collisions
  double time_s_ = 0.0;
  int decisions_ = 0;
  Outcome outcome_ = Outcome::kOngoing;
  std::vector<Event> events_;
  int intercepted_[2] = {0, 0};  // by team: UAVs removed by an interception
  std::size_t step_first_event_ = 0;
  std::string fault_;
  Recording* recording_;
};

/// The nearest live opponent of UAV `id`, or -1 when none is left (lowest id on ties).
int NearestOpponent(const Engagement& engagement, int id);

/// Why `event` removed its target, given the opponent the victim was aiming at
/// (its assigned or nearest target at the last decision, -1 if none).
RemovalCause CauseOf(const Engagement& engagement, const Event& event, int victim_target);

}  // namespace wingman::sim
