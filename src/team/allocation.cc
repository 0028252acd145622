#include "team/allocation.h"

#include <algorithm>
#include <limits>
#include <numeric>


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

// Each bait a distinct blue, maximising the summed bait score.
void AssignBaits(const sim::Engagement& e, const std::vector<int>& baits, const std::vector<int>& blues, Assignment& a) {
  if (baits.empty()) return;
  if (baits.size() <= 7) {
    std::vector<int> order(blues.size());
    std::iota(order.begin(), order.end(), 0);
    double best = -std::numeric_limits<double>::infinity();
    std::vector<int> best_order;
    do {  // permutations of the blues; the first baits.size() entries are used
      double s = 0.0;
      for (std::size_t k = 0; k < baits.size(); ++k) s += BaitScore(e, baits[k], blues[order[k]]);
      if (s > best + 1e-12) {
        best = s;
        best_order = order;
      }
      std::reverse(order.begin() + static_cast<std::ptrdiff_t>(baits.size()), order.end());
    } while (std::next_permutation(order.begin(), order.end()));
    for (std::size_t k = 0; k < baits.size(); ++k) a.target[baits[k]] = blues[best_order[k]];
    return;
  }
  std::vector<bool> taken(blues.size(), false);
  for (int bait : baits) {
    int best = -1;
    for (std::size_t j = 0; j < blues.size(); ++j)
      if (!taken[j] && (best < 0 || BaitScore(e, bait, blues[j]) > BaitScore(e, bait, blues[best]))) best = static_cast<int>(j);
    taken[best] = true;
    a.target[bait] = blues[best];
  }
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
  for (int blue : blues) {
    std::vector<int> ranked = reds;
    std::stable_sort(ranked.begin(), ranked.end(),
                     [&](int x, int y) { return PursuitScore(e, x, blue) > PursuitScore(e, y, blue); });
    ranked.resize(pursuers);
    double score = 0.0;
    for (int r : ranked) score += PursuitScore(e, r, blue);
    if (score > best_score + 1e-12) {
      best_score = score;
      best.reds = ranked;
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

void ObserveAssignedTargets(const sim::Engagement& e, sim::Team team, const Assignment& a, ObservationsByRole& out) {
  for (int r = 0; r < 2; ++r) {
    out.ids[r].clear();
    out.obs[r].clear();
  }
  for (int id : e.TeamIds(team)) {
    const int target = a.target[id];
    if (!e.uav(id).alive || target < 0 || !e.uav(target).alive) continue;
    const int r = static_cast<int>(a.role[id]);
    const sim::Observation o = sim::Observe(e.uav(id).state, e.uav(target).state, e.model());
    out.ids[r].push_back(id);
    out.obs[r].insert(out.obs[r].end(), o.begin(), o.end());
  }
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
  const bool due = last_decision_ < 0 || e.decisions() - last_decision_ >= period_ || alive != last_alive_;
  if (due) {
    switch (mode_) {
      case AllocationMode::kTableI: current_ = Allocate(e, team); break;
      case AllocationMode::kNearestPursuit: current_ = NearestPursuit(e, team); break;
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
