#include "sim/engagement.h"

#include <fmt/format.h>
#include <cassert>
#include <cmath>

#include "sim/dynamics.h"
#include "sim/initialisation.h"
#include "sim/rng.h"

namespace wingman::sim {

namespace {

bool Finite(const UavState& s) {
  return std::isfinite(s.x_m) && std::isfinite(s.y_m) && std::isfinite(s.z_m) && std::isfinite(s.v_mps) &&
         std::isfinite(s.gamma_rad) && std::isfinite(s.psi_rad);
}

bool Finite(const Controls& c) { return std::isfinite(c.nx) && std::isfinite(c.nz) && std::isfinite(c.phi_rad); }

std::vector<UavState> DrawStarts(const Model& model, const Scenario& scenario, std::uint64_t seed) {
  Rng rng(DeriveSeed(seed, 0));
  return InitialStates(model.init, scenario, rng);
}

}  // namespace

Engagement::Engagement(const Model& model, const Scenario& scenario, double time_limit_s, std::uint64_t seed,
                       Recording* recording)
    : Engagement(model, scenario, time_limit_s, DrawStarts(model, scenario, seed), recording) {
  if (recording_ != nullptr) recording_->seed = seed;
}

Engagement::Engagement(const Model& model, const Scenario& scenario, double time_limit_s, std::vector<UavState> starts,
                       Recording* recording)
    : model_(&model),
      scenario_(scenario),
      time_limit_s_(time_limit_s),
      intercepts_(model.interception),
      substeps_(SubstepsPerDecision(model.flight)),
      dt_s_(model.flight.decision_period_s / SubstepsPerDecision(model.flight)),
      recording_(recording) {
  assert(static_cast<int>(starts.size()) == scenario.red_count + scenario.blue_count);
  assert(starts.size() <= 2 * kMaxTeamSize);
  uavs_.resize(starts.size());
  previous_position_m_.resize(starts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) {
    Uav& u = uavs_[i];
    u.state = starts[i];
    const bool red = static_cast<int>(i) < scenario.red_count;
    u.team = red ? Team::kRed : Team::kBlue;
    u.team_index = red ? static_cast<int>(i) : static_cast<int>(i) - scenario.red_count;
    u.controls = {std::sin(u.state.gamma_rad), std::cos(u.state.gamma_rad), 0.0};
  }
  if (recording_ != nullptr) {
    recording_->scenario = scenario.Name();
    recording_->time_limit_s = time_limit_s;
    recording_->uavs.clear();
    recording_->frames.clear();
    recording_->events.clear();
    for (int i = 0; i < uav_count(); ++i) recording_->uavs.push_back({UavName(i), uavs_[i].team});
  }
}

int Engagement::AliveCount(Team team) const {
  int n = 0;
  for (const Uav& u : uavs_) n += (u.alive && u.team == team) ? 1 : 0;
  return n;
}

std::string Engagement::UavName(int id) const {
  const Uav& u = uavs_[id];
  return fmt::format("{}{}", TeamName(u.team), u.team_index);
}

std::vector<int> Engagement::TeamIds(Team team) const {
  std::vector<int> ids;
  for (int i = 0; i < uav_count(); ++i)
    if (uavs_[i].team == team) ids.push_back(i);
  return ids;
}

std::span<const Event> Engagement::LastStepEvents() const {
  return std::span<const Event>(events_).subspan(step_first_event_);
}

void Engagement::Fault(std::string message) {
  fault_ = std::move(message);
  outcome_ = Outcome::kStandoff;
}

void Engagement::Step(std::span<const Controls> controls) {
  assert(static_cast<int>(controls.size()) == uav_count());
  step_first_event_ = events_.size();
  if (done()) return;

  HeldControls held[kMaxTeamSize * 2];
  for (int i = 0; i < uav_count(); ++i) {
    Uav& u = uavs_[i];
    if (!u.alive) continue;
    if (!Finite(controls[i])) {
      Fault(
          fmt::format("controls of {} are not finite at t={:.1f} s (nx={}, nz={}, phi={}): "
                      "expected finite numbers",
                      UavName(i), time_s_, controls[i].nx, controls[i].nz, controls[i].phi_rad));
      RecordFrame(true);
      return;
    }
    u.controls = controls[i];
    held[i] = Hold(u.controls);
  }
  RecordFrame(true);
  ++decisions_;

  const double start_s = time_s_;
  for (int k = 1; k <= substeps_; ++k) {
    for (int i = 0; i < uav_count(); ++i) {
      Uav& u = uavs_[i];
      if (!u.alive) continue;
      previous_position_m_[i] = Position(u.state);
      Rk4Step(u.state, held[i], dt_s_, model_->flight);
      if (!Finite(u.state)) {
        Fault(
            fmt::format("the state of {} became non-finite at t={:.1f} s: expected finite "
                        "numbers (check the [flight] parameters and the controls)",
                        UavName(i), start_s + k * dt_s_));
      }
    }
    // the time is computed, not accumulated, so it stays exact at decisions
    time_s_ = start_s + k * dt_s_;
    if (numerical_fault()) break;
    Judge(k == substeps_);
    Settle();
    if (done()) break;
    if (k < substeps_) RecordFrame(false);  // the last substep is the next decision's frame
  }
  if (!done() && time_s_ >= time_limit_s_ - 1e-9) outcome_ = Outcome::kStandoff;
  if (done()) RecordFrame(true);
}

void Engagement::Judge(bool decision_instant) {
  const int n = uav_count();
  const std::size_t first_new = events_.size();
  const bool judge_interceptions = decision_instant || !model_->interception.at_decisions_only;
  for (int a = 0; a < n && judge_interceptions; ++a) {
    if (!uavs_[a].alive) continue;
    for (int b = 0; b < n; ++b) {
      if (b == a || !uavs_[b].alive || uavs_[b].team == uavs_[a].team) continue;
      if (intercepts_(uavs_[a].state, uavs_[b].state)) events_.push_back({time_s_, EventKind::kInterception, a, b});
    }
  }
  const double collision_sq = model_->airspace.collision_distance_m * model_->airspace.collision_distance_m;
  for (int a = 0; a < n; ++a) {
    if (!uavs_[a].alive) continue;
    for (int b = a + 1; b < n; ++b) {
      if (!uavs_[b].alive) continue;
      if (ClosestApproachSq(previous_position_m_[a], Position(uavs_[a].state), previous_position_m_[b],
                            Position(uavs_[b].state)) < collision_sq) {
        events_.push_back({time_s_, EventKind::kCollision, b, a});
        events_.push_back({time_s_, EventKind::kCollision, a, b});
      }
    }
  }
  for (int a = 0; a < n; ++a) {
    if (!uavs_[a].alive) continue;
    const double z = uavs_[a].state.z_m;
    if (z <= model_->airspace.altitude_min_m || z >= model_->airspace.altitude_max_m)
      events_.push_back({time_s_, EventKind::kOutOfBounds, -1, a});
  }
  // removals are applied together, after every judgement saw the same state
  for (std::size_t e = first_new; e < events_.size(); ++e) {
    Uav& victim = uavs_[events_[e].target];
    if (victim.alive && events_[e].kind == EventKind::kInterception) ++intercepted_[static_cast<int>(victim.team)];
    victim.alive = false;
  }
  if (recording_ != nullptr)
    recording_->events.insert(recording_->events.end(), events_.begin() + first_new, events_.end());
}

void Engagement::Settle() {
  const int red = AliveCount(Team::kRed);
  const int blue = AliveCount(Team::kBlue);
  if (red == 0 && blue == 0) {
    outcome_ = Outcome::kStandoff;  // simultaneous wipe-out
    return;
  }
  if (blue > 0 && red > 0) return;
  // one side is gone: with interceptions_only it counts only when every one of it was intercepted
  const Team gone = blue == 0 ? Team::kBlue : Team::kRed;
  const int size = gone == Team::kBlue ? scenario_.blue_count : scenario_.red_count;
  if (model_->outcome.interceptions_only && intercepted_[static_cast<int>(gone)] < size) {
    outcome_ = Outcome::kStandoff;
    return;
  }
  outcome_ = gone == Team::kBlue ? Outcome::kWin : Outcome::kLose;
}

int NearestOpponent(const Engagement& e, int id) {
  int best = -1;
  double best_sq = 0.0;
  for (int k = 0; k < e.uav_count(); ++k) {
    if (!e.uav(k).alive || e.uav(k).team == e.uav(id).team) continue;
    const Vec3 p = LineOfSight(e.uav(id).state, e.uav(k).state);
    const double d_sq = Dot(p, p);
    if (best < 0 || d_sq < best_sq) {
      best_sq = d_sq;
      best = k;
    }
  }
  return best;
}

RemovalCause CauseOf(const Engagement& e, const Event& event, int victim_target) {
  switch (event.kind) {
    case EventKind::kInterception:
      return event.by == victim_target ? RemovalCause::kInterceptedByTarget : RemovalCause::kInterceptedByOther;
    case EventKind::kCollision:
      return e.uav(event.by).team == e.uav(event.target).team ? RemovalCause::kCollisionTeammate
                                                              : RemovalCause::kCollisionOpponent;
    case EventKind::kOutOfBounds:
      return RemovalCause::kAirspaceExit;
  }
  return RemovalCause::kAirspaceExit;
}

void Engagement::RecordFrame(bool decision) {
  if (recording_ == nullptr) return;
  Frame f;
  f.t_s = time_s_;
  f.decision = decision;
  f.states.reserve(uavs_.size());
  for (const Uav& u : uavs_) {
    f.states.push_back(u.state);
    f.controls.push_back(u.controls);
    f.alive.push_back(u.alive ? 1 : 0);
  }
  recording_->frames.push_back(std::move(f));
  recording_->outcome = outcome_;
  recording_->duration_s = time_s_;
}

}  // namespace wingman::sim
