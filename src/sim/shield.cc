#include "sim/shield.h"

#include <algorithm>
#include <bit>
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

// Two UAVs at least this far apart at the start of a decision period hold no
// threat for each other during it: the matrix game prunes pairs farther apart
// than max(interception range, collision distance) + 2 v_max (period + collision
// horizon) + 1 m without a look (FirstEvent gives kNone), and closing at 2 v_max
// they end the period beyond the margin zone's range. One metre more than both,
// so that rounding cannot make this test disagree with the matrix game's.
double QuietDistance(const Model& m) {
  const double v = m.flight.speed_max_mps, period = m.flight.decision_period_s;
  const double pruned = std::max(m.interception.range_m, m.airspace.collision_distance_m) +
                        2.0 * v * (period + m.matrix_game.collision_horizon_s) + 1.0;
  const double margin = m.shield.margin_range_m > 0.0 ? m.shield.margin_range_m + 4.0 * v * period : 0.0;
  return std::max(pruned, margin) + 1.0;
}

bool FartherThan(const UavState& a, const UavState& b, double distance_m) {
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m, dz = b.z_m - a.z_m;
  return dx * dx + dy * dy + dz * dz >= distance_m * distance_m;
}

}  // namespace

bool SafetyShield::LevelsInside(const ActionRollouts& rollouts, int action) const {
  const UavState& s = rollouts.End(action);
  const double cos_gamma = rollouts.EndCosPitch(action);
  const double margin = model_.shield.airspace_margin_m;
  if (margin <= 0.0) return true;
  static const std::pair<double, double> loads = LoadRange();
  // levelling from pitch gamma on a vertical circle: the lift turns the path at
  // g (n - cos gamma) / v, gravity helping a push-over and hindering a pull-up; with
  // the load at its weakest over the manoeuvre (cos gamma -> 1 for the pull-up,
  // cos gamma for the push-over) the circle's radius is v^2 / (g n_eff)
  const double n_eff = s.gamma_rad >= 0.0 ? cos_gamma - loads.first : loads.second - 1.0;
  if (n_eff <= 0.0) return false;
  const double height_to_level = LevellingHeight(s, cos_gamma, n_eff, model_.flight.gravity_mps2);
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
  own_next_id_ = -1;
}

void SafetyShield::ForgetOwnNextUnlessFor(int id) {
  if (own_next_id_ == id) return;
  own_ready_.assign(kActionCount, 0);
  own_next_id_ = id;
}

const ActionRollouts& SafetyShield::Next(std::vector<ActionRollouts>& cache, std::vector<std::uint8_t>& ready, int slot,
                                         const UavState& from) {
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
  return with_margin && event == PeriodEvent::kNone && margin_ != nullptr &&
         (*margin_)(opp.End(j), opp.EndVelocity(j), own.End(i), own.EndVelocity(i));
}

namespace {

// The bits of the events that remove the UAV, and of those where nothing happens.
struct EventBits {
  unsigned removes = 0, quiet = 0;
};

EventBits Bits(std::span<const PeriodEvent> events) {
  EventBits bits;
  for (int n = 0; n < kActionCount; ++n) {
    bits.removes |= Removes(events[n]) ? 1u << n : 0u;
    bits.quiet |= events[n] == PeriodEvent::kNone ? 1u << n : 0u;
  }
  return bits;
}

}  // namespace

unsigned SafetyShield::LastPeriodThreats(const ActionRollouts& own, int i, const ActionRollouts& opp,
                                         bool with_margin) const {
  const SimdKernel kernel = ActiveRolloutKernel();
  if (kernel == SimdKernel::kScalar) {
    unsigned threats = 0;
    for (int j = 0; j < kActionCount; ++j) threats |= LastPeriodThreat(own, i, opp, j, with_margin) ? 1u << j : 0u;
    return threats;
  }
  PeriodEvent events[kLanes];
  game_->FirstEvents(own, i, opp, events);
  const EventBits bits = Bits(events);
  if (!with_margin || margin_ == nullptr || bits.quiet == 0) return bits.removes;
  // the margin zone where nothing else happened: each opponent action's end against own action i's
  return bits.removes | (InterceptsLanes(opp.lanes().back(), own.lanes().back(), i, true, margin_->range_sq_m2,
                                         margin_->cos_antenna_train_max, margin_->cos_aspect_max, kernel) &
                         bits.quiet);
}

bool SafetyShield::Doomed(int id, int i, int k, int j, bool with_margin) {
  const bool fresh = own_ready_[i] == 0;
  const ActionRollouts& own = Next(own_next_, own_ready_, i, rollouts_[id].End(i));
  std::array<std::uint8_t, kActionCount>& open = own_next_open_[i];
  if (fresh)  // the next period's actions that neither leave the airspace nor end past its margin
    for (int i2 = 0; i2 < kActionCount; ++i2) open[i2] = !own.LeavesAirspace(i2) && LevelsInside(own, i2) ? 1 : 0;
  if (FartherThan(rollouts_[id].End(i), rollouts_[k].End(j), QuietDistance(model_))) {
    // the opponent cannot threaten it next period: doomed only if every own action leaves the airspace
    for (int i2 = 0; i2 < kActionCount; ++i2)
      if (open[i2] != 0) return false;
    return true;
  }
  const ActionRollouts& opp = Next(opp_next_, opp_ready_, k * kActionCount + j, rollouts_[k].End(j));
  const SimdKernel kernel = ActiveRolloutKernel();
  if (kernel == SimdKernel::kScalar) {
    for (int i2 = 0; i2 < kActionCount; ++i2)
      if (open[i2] != 0 && !Threatened(own, i2, opp, with_margin)) return false;  // i2 escapes whatever opp does
    return true;
  }
  // the own actions that the opponent action which threatened last threatens, as one
  // column (in a doomed state it settles most of them at once); then each action left,
  // against every opponent action as one row: the first with no threat escapes
  unsigned left = 0;
  for (int i2 = 0; i2 < kActionCount; ++i2) left |= open[i2] != 0 ? 1u << i2 : 0u;
  if (threat_hint_ >= 0 && left != 0) left &= ~ThreatsToOwnActions(own, opp, threat_hint_, with_margin, kernel);
  for (; left != 0; left &= left - 1) {
    const unsigned threats = LastPeriodThreats(own, std::countr_zero(left), opp, with_margin);
    if (threats == 0) return false;  // it escapes whatever opp does
    threat_hint_ = std::countr_zero(threats);
  }
  return true;
}

unsigned SafetyShield::ThreatsToOwnActions(const ActionRollouts& own, const ActionRollouts& opp, int j,
                                           bool with_margin, SimdKernel kernel) const {
  PeriodEvent events[kLanes];
  game_->FirstEventsAgainst(own, opp, j, events);
  const EventBits bits = Bits(events);
  if (!with_margin || margin_ == nullptr || bits.quiet == 0) return bits.removes;
  // the margin zone where nothing else happened: opponent action j's end against each own action's
  return bits.removes | (InterceptsLanes(own.lanes().back(), opp.lanes().back(), j, false, margin_->range_sq_m2,
                                         margin_->cos_antenna_train_max, margin_->cos_aspect_max, kernel) &
                         bits.quiet);
}

bool SafetyShield::Threatened(const ActionRollouts& own, int i, const ActionRollouts& opp, bool with_margin) {
  // the opponent action that threatened last is tried first: one pair settles most
  // doomed actions (the answer does not depend on the order)
  if (threat_hint_ >= 0 && LastPeriodThreat(own, i, opp, threat_hint_, with_margin)) return true;
  for (int j = 0; j < kActionCount; ++j) {
    if (j == threat_hint_ || !LastPeriodThreat(own, i, opp, j, with_margin)) continue;
    threat_hint_ = j;
    return true;
  }
  return false;
}

ThreatCounts SafetyShield::Threats(const Engagement& e, int id, std::span<const int> chosen) {
  assert(game_ != nullptr && id < static_cast<int>(rollouts_.size()));
  ForgetOwnNextUnlessFor(id);
  const ActionRollouts& own = rollouts_[id];
  ThreatCounts threats{};
  int pairs = 0;
  for (int k = 0; k < e.uav_count(); ++k) {
    if (!e.uav(k).alive || e.uav(k).team == e.uav(id).team) continue;
    pairs += kActionCount;
    PeriodEvent events[kLanes];
    for (int i = 0; i < kActionCount; ++i) {
      if (own.LeavesAirspace(i)) continue;
      if (model_.shield.depth < 2) {
        threats[i] += std::popcount(LastPeriodThreats(own, i, rollouts_[k]));
        continue;
      }
      game_->FirstEvents(own, i, rollouts_[k], events);
      for (int j = 0; j < kActionCount; ++j)
        threats[i] += Removes(events[j]) || (events[j] == PeriodEvent::kNone && Doomed(id, i, k, j)) ? 1 : 0;
    }
  }
  for (int i = 0; i < kActionCount; ++i) {
    if (own.LeavesAirspace(i) || !LevelsInside(own, i) || HitsTeammate(e, id, i, chosen)) threats[i] = pairs + 1;
  }
  return threats;
}

bool SafetyShield::HitsTeammate(const Engagement& e, int id, int i, std::span<const int> chosen) const {
  if (!model_.shield.teammates) return false;
  for (std::size_t mate = 0; mate < chosen.size(); ++mate) {
    const int m = static_cast<int>(mate);
    if (m == id || chosen[mate] < 0 || !e.uav(m).alive || e.uav(m).team != e.uav(id).team) continue;
    if (game_->FirstEvent(rollouts_[id], i, rollouts_[m], chosen[mate], false) == PeriodEvent::kCollision) return true;
  }
  return false;
}

bool SafetyShield::Safe(const Engagement& e, int id, int i, std::span<const int> chosen) {
  const ActionRollouts& own = rollouts_[id];
  if (own.LeavesAirspace(i) || !LevelsInside(own, i) || HitsTeammate(e, id, i, chosen)) return false;
  const auto opponent = [&](int k) { return e.uav(k).alive && e.uav(k).team != e.uav(id).team; };
  // the period's own removals first: each is one comparison, where a depth-2 proof is a search
  events_.resize(static_cast<std::size_t>(e.uav_count()) * kActionCount);
  for (int k = 0; k < e.uav_count(); ++k) {
    if (!opponent(k)) continue;
    if (model_.shield.depth < 2) {
      if (LastPeriodThreats(own, i, rollouts_[k]) != 0) return false;
      continue;
    }
    const std::span<PeriodEvent> events(events_.data() + static_cast<std::ptrdiff_t>(k) * kActionCount, kActionCount);
    game_->FirstEvents(own, i, rollouts_[k], events);
    if (std::any_of(events.begin(), events.end(), Removes)) return false;
  }
  if (model_.shield.depth < 2) return true;
  for (int k = 0; k < e.uav_count(); ++k) {
    if (!opponent(k)) continue;
    for (int j = 0; j < kActionCount; ++j) {
      if (events_[k * kActionCount + j] == PeriodEvent::kNone && Doomed(id, i, k, j)) return false;
    }
  }
  return true;
}

int SafetyShield::FirstSafeByPreference(const Engagement& e, int id, std::span<const float> preference,
                                        std::span<const int> chosen) {
  std::array<int, kActionCount> order{};
  for (int i = 0; i < kActionCount; ++i) {
    if (std::isnan(preference[i])) return -1;
    order[i] = i;
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return preference[a] > preference[b]; });
  ForgetOwnNextUnlessFor(id);
  for (int i : order)
    if (Safe(e, id, i, chosen)) return i;
  return -1;
}

ThreatKind SafetyShield::Kind(const Engagement& e, int id, int action, std::span<const int> chosen) {
  assert(game_ != nullptr && id < static_cast<int>(rollouts_.size()));
  ForgetOwnNextUnlessFor(id);
  const ActionRollouts& own = rollouts_[id];
  if (own.LeavesAirspace(action)) return ThreatKind::kCrash;
  if (HitsTeammate(e, id, action, chosen)) return ThreatKind::kCrash;
  ThreatKind worst = LevelsInside(own, action) ? ThreatKind::kNone : ThreatKind::kMargin;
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
  assert(preference.size() == static_cast<std::size_t>(kActionCount));
  int action = FirstSafeByPreference(e, id, preference, chosen);
  if (action < 0) {
    const ThreatCounts threats = Threats(e, id, chosen);
    const bool any_safe = *std::min_element(threats.begin(), threats.end()) == 0;
    if (any_safe || !model_.shield.matrix_game_when_unsafe) {
      action = Choose(preference, threats);
    } else {
      LiveOpponentRollouts(e, id, rollouts_, opponents_);
      action = FewestThreatsThenPreferred(game_->Score(rollouts_[id], opponents_), threats);
    }
  }
  ++tally_.decisions;
  const auto first = std::max_element(preference.begin(), preference.end()) - preference.begin();
  tally_.overrides += action != first ? 1 : 0;
  return action;
}

}  // namespace wingman::sim
