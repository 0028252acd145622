// Role and target allocation of the red team (paper Table I), as one rule for
// any N vs M that gives Table I's assignments for 2v1, 2v2 and 3v2.
//
// With n live reds and m live blues: b = min(m - 1, n - 1) reds bait and the
// other p = n - b form one pursuit group on one blue. The group is, over every
// blue j, the p reds with the highest pursuit reward against j, taking the blue
// whose group scores highest (the score is a sum over reds, so the best group
// for a blue is simply its top p). Each bait gets a distinct remaining blue, the
// assignment that maximises the summed bait reward (the Hungarian method,
// team/assignment_solver.h). So 2v1 and 3v1 are all-pursuit, 2v2 is one pursuer and one
// bait, 3v2 is a 2-on-1 pursuit group and one bait; when the group's target
// falls, the next allocation sees one blue fewer and switches mode by itself.
#pragma once

#include <algorithm>
#include <array>
#include <vector>

#include "sim/engagement.h"
#include "sim/observation.h"
#include "sim/reward.h"

namespace wingman::team {

struct Assignment {
  std::vector<int> target;      // by UAV id: the assigned opponent id, -1 if none
  std::vector<sim::Role> role;  // by UAV id (meaningful for the allocating team)
  int pursuit_target = -1;      // the pursuit group's blue
  int pursuers = 0, baits = 0;
};

/// How many of n live reds bait against m live blues: min(m - 1, n - 1).
inline int BaitCount(int reds, int blues) { return std::min(blues - 1, reds - 1); }

/// Allocates roles and targets for `team`'s live UAVs from the engagement now.
Assignment Allocate(const sim::Engagement& engagement, sim::Team team);

/// Targets for roles that are already fixed (`roles` by UAV id), as in the
/// paper's multi-UAV training: every live pursuer joins one group on the blue
/// where their summed pursuit score is highest; the baits take distinct other
/// blues by bait score, sharing the blues (the group's included) when too few
/// are left.
Assignment AllocateTargets(const sim::Engagement& engagement, sim::Team team, const std::vector<sim::Role>& roles);

/// team-extend's roles (beyond the paper; docs/MODEL.md §16): every red a pursuer of its
/// nearest live blue, except that where two or more reds pursue one blue and all of them are
/// in a slow, close fight with it (model().allocation's extend_speed_mps, extend_fight_range_m),
/// seen so at an allocation at least extend_after_s ago and still so now, the red that blue's
/// nose is furthest from, once at least extend_leave_rad off, leaves the fight (the free
/// fighter: role kBait, flying the drag manoeuvre's scores, sim/evasion.h) until it is
/// extend_range_m from that blue or has been out extend_max_s; then it pursues again and that
/// blue's clock restarts (at extend_after_s = 0 a red can leave again at once if the fight is
/// still slow and close). At most one red is out per blue at a time. It remembers who is
/// out, so one per team policy, Reset for every episode.
class ExtendRoles {
 public:
  void Reset();
  Assignment Allocate(const sim::Engagement& engagement, sim::Team team);
  /// Whether the roles change now (the allocation is due): a red that is out comes back in
  /// (its blue fell, or it is far enough or has been out long enough), or one leaves.
  bool ChangeDue(const sim::Engagement& engagement, const Assignment& current, sim::Team team) const;

 private:
  bool Returns(const sim::Engagement& engagement, int red) const;
  // The red that leaves the fight on `blue` now, or -1: no red is out on it, two or more
  // pursue it in a slow and close fight, seen so at an allocation at least extend_after_s ago,
  // and its nose is at least extend_leave_rad off that red.
  int FreeFighter(const sim::Engagement& engagement, const Assignment& a, sim::Team team, int blue) const;
  std::vector<int> fight_since_;  // by blue id: the allocation's decision since which a slow fight is on it, or -1
  std::vector<int> out_since_;    // by red id: the decision it left the fight, or -1
  std::vector<int> out_from_;     // by red id: the blue it left
};

/// Every red UAV a pursuer of its nearest live opponent (the shipped team; no roles).
Assignment NearestPursuit(const sim::Engagement& engagement, sim::Team team);

/// The live UAVs of a team that have a live assigned target, split by role
/// (index static_cast<int>(Role)), with each one's observation of that target.
struct ObservationsByRole {
  std::vector<int> ids[2];
  std::vector<float> obs[2];  // sim::ObservationSize(presets[role]) floats per id, in ids' order
};
/// Which preset each role's network observes, by role index.
using RolePresets = std::array<sim::ObservationPreset, 2>;
inline constexpr RolePresets kPaperPresets = {sim::ObservationPreset::kPaper, sim::ObservationPreset::kPaper};
/// Fills `out` from `assignment` (what a team policy and the multi-UAV training
/// environment both feed their networks).
void ObserveAssignedTargets(const sim::Engagement& engagement, sim::Team team, const Assignment& assignment,
                            ObservationsByRole& out, const RolePresets& presets = kPaperPresets);

enum class AllocationMode {
  kTableI,             // roles and targets re-allocated (evaluation, paper Table I)
  kNearestPursuit,     // no roles: every red on its nearest live blue (the shipped team)
  kExtend,             // nearest pursuit, a red in a slow fight of two on one blue leaving it for a while (ExtendRoles)
  kRolesFixedAtStart,  // roles from the first allocation, then targets only (training)
};

/// Whether a team flying `mode` flies the bait network (so needs a bait model): every mode
/// that makes baits, except kExtend, whose free fighter flies the drag manoeuvre.
inline bool NeedsBaitModel(AllocationMode mode) {
  switch (mode) {  // no default: a new mode must say
    case AllocationMode::kTableI:
    case AllocationMode::kRolesFixedAtStart:
      return true;
    case AllocationMode::kNearestPursuit:
    case AllocationMode::kExtend:
      return false;
  }
  return true;  // unreachable
}

/// Re-runs the allocation every model().allocation.period_decisions decisions and
/// after every removal (paper V-C: every 10 decision steps or after a UAV is intercepted).
class Allocator {
 public:
  explicit Allocator(AllocationMode mode = AllocationMode::kTableI) : mode_(mode) {}
  void Reset() {
    last_decision_ = -1;
    fixed_roles_.clear();
    extend_.Reset();
  }
  /// The assignment for the current decision, re-allocated when due.
  const Assignment& Update(const sim::Engagement& engagement, sim::Team team);
  /// How many allocations ran since Reset (for tests).
  int allocations() const { return allocations_; }

 private:
  AllocationMode mode_;
  std::vector<sim::Role> fixed_roles_;  // kRolesFixedAtStart: by UAV id, from the first allocation
  ExtendRoles extend_;                  // kExtend
  int last_decision_ = -1;
  int last_alive_ = -1;
  int allocations_ = 0;
  Assignment current_;
};

}  // namespace wingman::team
