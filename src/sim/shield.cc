#include "sim/shield.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

#include "sim/actions.h"

namespace wingman::sim {

namespace {

bool Removes(PeriodEvent event) { return event == PeriodEvent::kIntercepted || event == PeriodEvent::kCollision; }

// The action table's strongest pull-up and push-over normal loads.
std::pair<double, double> LoadRange() {
  double low = ActionControls(0).nz, high = low;
  for (int a = 1; a < kActionCount; ++a) {
    low = std::min(low, ActionControls(a).nz);
    high = std::max(high, ActionControls(a).nz);
  }
  return {low, high};
}

}  // namespace

bool SafetyShield::LevelsInside(const UavState& s) const {
  const double margin = model_.shield.airspace_margin_m;
  if (margin <= 0.0) return true;
  static const std::pair<double, double> loads = LoadRange();
  // levelling from pitch gamma on a vertical circle: the lift turns the path at
  // g (n - cos gamma) / v, gravity helping a push-over and hindering a pull-up; with
  // the load at its weakest over the manoeuvre (cos gamma -> 1 for the pull-up,
  // cos gamma for the push-over) the circle's radius is v^2 / (g n_eff)
  const double n_eff = s.gamma_rad >= 0.0 ? std::cos(s.gamma_rad) - loads.first : loads.second - 1.0;
  if (n_eff <= 0.0) return false;
  const double height_to_level = LevellingHeight(s, n_eff, model_.flight.gravity_mps2);
  if (s.gamma_rad >= 0.0) return s.z_m + height_to_level < model_.airspace.altitude_max_m - margin;
  return s.z_m - height_to_level > model_.airspace.altitude_min_m + margin;
}

void SafetyShield::Prepare(const Engagement& e) {
  if (source_model_ != &e.model()) {
    model_ = e.model();
    model_.matrix_game.plain = false;
    game_ = std::make_unique<MatrixGame>(model_);
    margin_.reset();
    if (model_.shield.margin_range_m > 0.0) {
      InterceptionParams zone = model_.interception;
      zone.range_m = model_.shield.margin_range_m;
      zone.antenna_train_max_rad = model_.shield.margin_antenna_train_rad;
      margin_ = std::make_unique<InterceptionTest>(zone);
    }
    source_model_ = &e.model();
  }
  rollouts_.resize(e.uav_count());
  for (int id = 0; id < e.uav_count(); ++id)
    if (e.uav(id).alive) rollouts_[id].Compute(e.uav(id).state, model_);
  opp_next_.resize(static_cast<std::size_t>(e.uav_count()) * kActionCount);
  opp_ready_.assign(opp_next_.size(), 0);
  own_next_.resize(kActionCount);
}

const ActionRollouts& SafetyShield::Next(std::vector<ActionRollouts>& cache, std::vector<std::uint8_t>& ready,
                                         int slot, const UavState& from) {
  if (ready[slot] == 0) {
    cache[slot].Compute(from, model_);
    ready[slot] = 1;
  }
  return cache[slot];
}

bool SafetyShield::LastPeriodThreat(const ActionRollouts& own, int i, const ActionRollouts& opp, int j,
                                    bool with_margin) const {
  const PeriodEvent event = game_->FirstEvent(own, i, opp, j);
  if (Removes(event)) return true;
  return with_margin && event == PeriodEvent::kNone && margin_ != nullptr && (*margin_)(opp.End(j), own.End(i));
}

bool SafetyShield::Doomed(int id, int i, int k, int j, bool with_margin) {
  const ActionRollouts& own = Next(own_next_, own_ready_, i, rollouts_[id].End(i));
  const ActionRollouts& opp = Next(opp_next_, opp_ready_, k * kActionCount + j, rollouts_[k].End(j));
  for (int i2 = 0; i2 < kActionCount; ++i2) {
    if (own.LeavesAirspace(i2) || !LevelsInside(own.End(i2))) continue;
    bool threatened = false;
    for (int j2 = 0; j2 < kActionCount && !threatened; ++j2) threatened = LastPeriodThreat(own, i2, opp, j2, with_margin);
    if (!threatened) return false;  // i2 escapes whatever opp does
  }
  return true;
}

ThreatCounts SafetyShield::Threats(const Engagement& e, int id, std::span<const int> chosen) {
  assert(game_ != nullptr && id < static_cast<int>(rollouts_.size()));
  own_ready_.assign(kActionCount, 0);
  const ActionRollouts& own = rollouts_[id];
  ThreatCounts threats{};
  int pairs = 0;
  for (int k = 0; k < e.uav_count(); ++k) {
    if (!e.uav(k).alive || e.uav(k).team == e.uav(id).team) continue;
    pairs += kActionCount;
    for (int i = 0; i < kActionCount; ++i) {
      if (own.LeavesAirspace(i)) continue;
      for (int j = 0; j < kActionCount; ++j) {
        bool threat = false;
        if (model_.shield.depth < 2) {
          threat = LastPeriodThreat(own, i, rollouts_[k], j);
        } else {
          const PeriodEvent event = game_->FirstEvent(own, i, rollouts_[k], j);
          threat = Removes(event) || (event == PeriodEvent::kNone && Doomed(id, i, k, j));
        }
        threats[i] += threat ? 1 : 0;
      }
    }
  }
  for (int i = 0; i < kActionCount; ++i) {
    bool bad = own.LeavesAirspace(i) || !LevelsInside(own.End(i));
    for (std::size_t mate = 0; mate < chosen.size() && !bad && model_.shield.teammates; ++mate) {
      const int m = static_cast<int>(mate);
      if (m == id || chosen[mate] < 0 || !e.uav(m).alive || e.uav(m).team != e.uav(id).team) continue;
      bad = game_->FirstEvent(own, i, rollouts_[m], chosen[mate], false) == PeriodEvent::kCollision;
    }
    if (bad) threats[i] = pairs + 1;
  }
  return threats;
}

ThreatKind SafetyShield::Kind(const Engagement& e, int id, int action, std::span<const int> chosen) {
  assert(game_ != nullptr && id < static_cast<int>(rollouts_.size()));
  own_ready_.assign(kActionCount, 0);
  const ActionRollouts& own = rollouts_[id];
  if (own.LeavesAirspace(action)) return ThreatKind::kCrash;
  for (std::size_t mate = 0; mate < chosen.size() && model_.shield.teammates; ++mate) {
    const int m = static_cast<int>(mate);
    if (m == id || chosen[mate] < 0 || !e.uav(m).alive || e.uav(m).team != e.uav(id).team) continue;
    if (game_->FirstEvent(own, action, rollouts_[m], chosen[mate], false) == PeriodEvent::kCollision)
      return ThreatKind::kCrash;
  }
  ThreatKind worst = LevelsInside(own.End(action)) ? ThreatKind::kNone : ThreatKind::kMargin;
  for (int k = 0; k < e.uav_count(); ++k) {
    if (!e.uav(k).alive || e.uav(k).team == e.uav(id).team) continue;
    for (int j = 0; j < kActionCount; ++j) {
      const PeriodEvent event = game_->FirstEvent(own, action, rollouts_[k], j);
      if (event == PeriodEvent::kIntercepted) return ThreatKind::kIntercepted;
      if (Removes(event)) worst = ThreatKind::kCrash;
      if (event != PeriodEvent::kNone || worst == ThreatKind::kCrash) continue;
      if (model_.shield.depth < 2) {
        if (LastPeriodThreat(own, action, rollouts_[k], j)) worst = ThreatKind::kMargin;
      } else if (Doomed(id, action, k, j)) {
        // doomed whatever it does next: by a removal, or only by the margin zone
        if (Doomed(id, action, k, j, false)) return ThreatKind::kIntercepted;
        worst = ThreatKind::kMargin;
      }
    }
  }
  return worst;
}

namespace {

template <class Preference>
int FewestThreatsThenPreferred(const Preference& preference, const ThreatCounts& threats) {
  int best = 0;
  for (int i = 1; i < kActionCount; ++i) {
    if (threats[i] < threats[best] || (threats[i] == threats[best] && preference[i] > preference[best])) best = i;
  }
  return best;
}

}  // namespace

int SafetyShield::Choose(std::span<const float> preference, const ThreatCounts& threats) {
  assert(preference.size() == static_cast<std::size_t>(kActionCount));
  return FewestThreatsThenPreferred(preference, threats);
}

int SafetyShield::Decide(const Engagement& e, int id, std::span<const float> preference, std::span<const int> chosen) {
  const ThreatCounts threats = Threats(e, id, chosen);
  const bool any_safe = *std::min_element(threats.begin(), threats.end()) == 0;
  int action = 0;
  if (any_safe || !model_.shield.matrix_game_when_unsafe) {
    action = Choose(preference, threats);
  } else {
    LiveOpponentRollouts(e, id, rollouts_, opponents_);
    action = FewestThreatsThenPreferred(game_->Score(rollouts_[id], opponents_), threats);
  }
  ++tally_.decisions;
  const auto first = std::max_element(preference.begin(), preference.end()) - preference.begin();
  tally_.overrides += action != first ? 1 : 0;
  return action;
}

}  // namespace wingman::sim
