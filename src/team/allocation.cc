#include "team/allocation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "team/assignment_solver.h"

namespace wingman::team {

namespace {

double PursuitScore(const sim::Engagement& e, int red, int blue) {
  return sim::PursuitShaping(e.uav(red).state, e.uav(blue).state, e.model().pursuit, e.model().flight.speed_max_mps);
}

double BaitScore(const sim::Engagement& e, int red, int blue) {
  return sim::BaitReward(e.uav(red).state, e.uav(blue).state, sim::Fate::kFlying, e.model().bait,
                         e.model().interception.range_m);
}

std::vector<int> LiveIds(const sim::Engagement& e, sim::Team team) {
  std::vector<int> ids;
  for (int id : e.TeamIds(team))
    if (e.uav(id).alive) ids.push_back(id);
  return ids;
}

Assignment Empty(const sim::Engagement& e) {
  Assignment a;
  a.target.assign(e.uav_count(), -1);
  a.role.assign(e.uav_count(), sim::Role::kPursuit);
  return a;
}

// Each bait a distinct blue, maximising the summed bait score (exactly, by the
// Hungarian method: 16 v 16 costs microseconds; bench BM_Allocate).
void AssignBaits(const sim::Engagement& e, const std::vector<int>& baits, const std::vector<int>& blues,
                 Assignment& a) {
  if (baits.empty()) return;
  std::vector<std::vector<double>> score(baits.size(), std::vector<double>(blues.size()));
  for (std::size_t k = 0; k < baits.size(); ++k)
    for (std::size_t j = 0; j < blues.size(); ++j) score[k][j] = BaitScore(e, baits[k], blues[j]);
  const std::vector<int> column = MaxScoreAssignment(score);
  for (std::size_t k = 0; k < baits.size(); ++k) a.target[baits[k]] = blues[column[k]];
}

struct Group {
  std::vector<int> reds;
  int target = -1;
};

// For each blue its top-p reds by pursuit score; the blue whose group scores
// highest (the score is a sum over reds, so the best group for a blue is its top p).
Group BestGroup(const sim::Engagement& e, const std::vector<int>& reds, int pursuers, const std::vector<int>& blues) {
  Group best;
  if (pursuers <= 0) return best;
  double best_score = -std::numeric_limits<double>::infinity();
  std::vector<double> scores(reds.size());
  std::vector<std::size_t> order(reds.size());
  for (int blue : blues) {
    for (std::size_t k = 0; k < reds.size(); ++k) scores[k] = PursuitScore(e, reds[k], blue);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return scores[x] > scores[y]; });
    double score = 0.0;
    for (int k = 0; k < pursuers; ++k) score += scores[order[k]];
    if (score > best_score + 1e-12) {
      best_score = score;
      best.reds.clear();
      for (int k = 0; k < pursuers; ++k) best.reds.push_back(reds[order[k]]);
      best.target = blue;
    }
  }
  return best;
}

}  // namespace

Assignment Allocate(const sim::Engagement& e, sim::Team team) {
  Assignment a = Empty(e);
  const std::vector<int> reds = LiveIds(e, team);
  const std::vector<int> blues = LiveIds(e, sim::Opponent(team));
  if (reds.empty() || blues.empty()) return a;
  const int n = static_cast<int>(reds.size()), m = static_cast<int>(blues.size());
  const int baits = BaitCount(n, m);
  const int pursuers = n - baits;

  const Group group = BestGroup(e, reds, pursuers, blues);
  for (int r : group.reds) {
    a.role[r] = sim::Role::kPursuit;
    a.target[r] = group.target;
  }
  std::vector<int> bait_reds, free_blues;
  for (int r : reds)
    if (std::find(group.reds.begin(), group.reds.end(), r) == group.reds.end()) bait_reds.push_back(r);
  for (int b : blues)
    if (b != group.target) free_blues.push_back(b);
  for (int r : bait_reds) a.role[r] = sim::Role::kBait;
  AssignBaits(e, bait_reds, free_blues, a);
  a.pursuit_target = group.target;
  a.pursuers = pursuers;
  a.baits = baits;
  return a;
}

Assignment AllocateTargets(const sim::Engagement& e, sim::Team team, const std::vector<sim::Role>& roles) {
  Assignment a = Empty(e);
  const std::vector<int> blues = LiveIds(e, sim::Opponent(team));
  std::vector<int> pursuers, baits;
  for (int r : LiveIds(e, team)) (roles.at(r) == sim::Role::kBait ? baits : pursuers).push_back(r);
  if (blues.empty()) return a;
  const Group group = BestGroup(e, pursuers, static_cast<int>(pursuers.size()), blues);
  for (int r : group.reds) a.target[r] = group.target;
  std::vector<int> free_blues;
  for (int b : blues)
    if (b != group.target) free_blues.push_back(b);
  if (free_blues.size() >= baits.size()) {
    AssignBaits(e, baits, free_blues, a);
  } else {  // too few blues left for distinct ones: each bait the blue it baits best
    for (int bait : baits)
      for (int b : blues)
        if (a.target[bait] < 0 || BaitScore(e, bait, b) > BaitScore(e, bait, a.target[bait])) a.target[bait] = b;
  }
  for (int r : baits) a.role[r] = sim::Role::kBait;
  a.pursuit_target = group.target;
  a.pursuers = static_cast<int>(pursuers.size());
  a.baits = static_cast<int>(baits.size());
  return a;
}

void ObserveAssignedTargets(const sim::Engagement& e, sim::Team team, const Assignment& a, ObservationsByRole& out,
                            const RolePresets& presets) {
  for (int r = 0; r < 2; ++r) {
    out.ids[r].clear();
    out.obs[r].clear();
  }
  for (int id : e.TeamIds(team)) {
    const int target = a.target[id];
    if (!e.uav(id).alive || target < 0 || !e.uav(target).alive) continue;
    const int r = static_cast<int>(a.role[id]);
    const std::size_t at = out.obs[r].size();
    out.obs[r].resize(at + sim::ObservationSize(presets[r]));
    sim::ObserveInto(e, id, target, presets[r], std::span<float>(out.obs[r]).subspan(at));
    out.ids[r].push_back(id);
  }
}

namespace {

// Makes pursuer `red` of `a` a bait of blue `target` (the free fighter).
void MakeBait(Assignment& a, int red, int target) {
  a.target[red] = target;
  a.role[red] = sim::Role::kBait;
  --a.pursuers;
  ++a.baits;
}

int Decisions(const sim::Engagement& e, double seconds) {
  return static_cast<int>(std::llround(seconds / e.model().flight.decision_period_s));
}

// The pursuers on blue `blue` in `a`, and whether a red is out of the fight on it.
struct OnBlue {
  std::vector<int> pursuers;
  bool someone_out = false;
};
OnBlue On(const sim::Engagement& e, const Assignment& a, sim::Team team, int blue) {
  OnBlue on;
  for (int r : LiveIds(e, team)) {
    if (a.target[r] != blue) continue;
    if (a.role[r] == sim::Role::kPursuit)
      on.pursuers.push_back(r);
    else
      on.someone_out = true;
  }
  return on;
}

// Whether the blue and every red in `reds` are slower than extend_speed_mps, the reds within
// extend_fight_range_m of the blue: a turning fight that has bled its speed.
bool SlowAndClose(const sim::Engagement& e, const std::vector<int>& reds, int blue) {
  const sim::AllocationParams& p = e.model().allocation;
  return e.uav(blue).state.v_mps < p.extend_speed_mps && std::all_of(reds.begin(), reds.end(), [&](int r) {
           return e.uav(r).state.v_mps < p.extend_speed_mps &&
                  sim::Relate(e.uav(r).state, e.uav(blue).state).distance_m < p.extend_fight_range_m;
         });
}

}  // namespace

void ExtendRoles::Reset() {
  fight_since_.clear();
  out_since_.clear();
  out_from_.clear();
}

bool ExtendRoles::Returns(const sim::Engagement& e, int red) const {
  const int blue = out_from_[red];
  if (!e.uav(blue).alive) return true;
  const sim::AllocationParams& p = e.model().allocation;
  return sim::Relate(e.uav(red).state, e.uav(blue).state).distance_m >= p.extend_range_m ||
         e.decisions() - out_since_[red] >= Decisions(e, p.extend_max_s);
}

int ExtendRoles::FreeFighter(const sim::Engagement& e, const Assignment& a, sim::Team team, int blue) const {
  const OnBlue on = On(e, a, team, blue);
  if (on.someone_out || on.pursuers.size() < 2 || fight_since_[blue] < 0 ||
      e.decisions() - fight_since_[blue] < Decisions(e, e.model().allocation.extend_after_s) ||
      !SlowAndClose(e, on.pursuers, blue))
    return -1;
  // the red the blue's nose is furthest from leaves, and only once that nose is far enough from it
  int free = -1;
  double away = -1.0;
  for (int r : on.pursuers) {
    const double ata = sim::Relate(e.uav(blue).state, e.uav(r).state).antenna_train_rad;
    if (ata > away) {
      away = ata;
      free = r;
    }
  }
  return away >= e.model().allocation.extend_leave_rad ? free : -1;
}

bool ExtendRoles::ChangeDue(const sim::Engagement& e, const Assignment& a, sim::Team team) const {
  if (out_since_.size() != static_cast<std::size_t>(e.uav_count())) return false;  // nothing allocated for it yet
  for (int r : LiveIds(e, team))
    if (out_since_[r] >= 0 && Returns(e, r)) return true;
  for (int b : LiveIds(e, sim::Opponent(team)))
    if (FreeFighter(e, a, team, b) >= 0) return true;
  return false;
}

Assignment ExtendRoles::Allocate(const sim::Engagement& e, sim::Team team) {
  const std::size_t n = static_cast<std::size_t>(e.uav_count());
  if (out_since_.size() != n) {
    fight_since_.assign(n, -1);
    out_since_.assign(n, -1);
    out_from_.assign(n, -1);
  }
  Assignment a = NearestPursuit(e, team);
  const int now = e.decisions();
  for (int r : LiveIds(e, team)) {  // who is out stays out until it returns
    if (out_since_[r] < 0) continue;
    if (Returns(e, r)) {
      if (e.uav(out_from_[r]).alive) fight_since_[out_from_[r]] = now;  // back in: the clock restarts
      out_since_[r] = -1;
    } else {
      MakeBait(a, r, out_from_[r]);
    }
  }
  for (int b : LiveIds(e, sim::Opponent(team))) {
    const OnBlue on = On(e, a, team, b);
    if (on.pursuers.size() < 2 || !SlowAndClose(e, on.pursuers, b)) {  // no slow fight on b (now)
      if (!on.someone_out) fight_since_[b] = -1;
      continue;
    }
    if (fight_since_[b] < 0) fight_since_[b] = now;
    const int free = FreeFighter(e, a, team, b);
    if (free < 0) continue;
    out_since_[free] = now;
    out_from_[free] = b;
    MakeBait(a, free, b);
  }
  return a;
}

Assignment NearestPursuit(const sim::Engagement& e, sim::Team team) {
  Assignment a = Empty(e);
  for (int r : LiveIds(e, team)) {
    a.target[r] = sim::NearestOpponent(e, r);
    ++a.pursuers;
  }
  return a;
}

const Assignment& Allocator::Update(const sim::Engagement& e, sim::Team team) {
  const int alive = e.AliveCount(sim::Team::kRed) + e.AliveCount(sim::Team::kBlue);
  const bool due = last_decision_ < 0 || e.decisions() - last_decision_ >= e.model().allocation.period_decisions ||
                   alive != last_alive_ || (mode_ == AllocationMode::kExtend && extend_.ChangeDue(e, current_, team));
  if (due) {
    switch (mode_) {
      case AllocationMode::kTableI:
        current_ = Allocate(e, team);
        break;
      case AllocationMode::kNearestPursuit:
        current_ = NearestPursuit(e, team);
        break;
      case AllocationMode::kExtend:
        current_ = extend_.Allocate(e, team);
        break;
      case AllocationMode::kRolesFixedAtStart:
        if (fixed_roles_.empty()) fixed_roles_ = Allocate(e, team).role;
        current_ = AllocateTargets(e, team, fixed_roles_);
        break;
    }
    last_decision_ = e.decisions();
    last_alive_ = alive;
    ++allocations_;
  }
  return current_;
}

}  // namespace wingman::team
