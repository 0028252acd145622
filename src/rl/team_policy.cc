#include "rl/team_policy.h"

#include "sim/actions.h"
#include "sim/observation.h"

namespace wingman::rl {

TeamPolicy::TeamPolicy(const std::filesystem::path& pursuit_model, const std::filesystem::path& bait_model, bool roles,
                       std::string spec)
    : spec_(std::move(spec)), pursuit_(pursuit_model, "pursuit"), allocator_(10, roles ? team::AllocationMode::kTableI : team::AllocationMode::kNearestPursuit) {
  if (pursuit_.info().role != "pursuit")
    throw ModelError(pursuit_model.string() + ": holds a " + pursuit_.info().role + " policy, expected a pursuit one");
  if (roles) {
    bait_ = std::make_unique<NetworkPolicy>(bait_model, "bait");
    if (bait_->info().role != "bait")
      throw ModelError(bait_model.string() + ": holds a " + bait_->info().role + " policy, expected a bait one");
  }
}

void TeamPolicy::Reset(const sim::Engagement&, sim::Team, std::uint64_t) {
  allocator_.Reset();
  assignment_ = {};
}

void TeamPolicy::Decide(const sim::Engagement& e, sim::Team team, std::span<sim::Controls> controls) {
  assignment_ = allocator_.Update(e, team);
  for (int r = 0; r < 2; ++r) {
    obs_[r].clear();
    ids_[r].clear();
  }
  for (int id = 0; id < e.uav_count(); ++id) {
    const sim::Uav& u = e.uav(id);
    if (u.team != team || !u.alive) continue;
    const int target = assignment_.target[id];
    if (target < 0 || !e.uav(target).alive) continue;
    const int r = assignment_.role[id] == sim::Role::kBait && bait_ ? 1 : 0;
    const sim::Observation o = sim::Observe(u.state, e.uav(target).state, e.model());
    obs_[r].insert(obs_[r].end(), o.begin(), o.end());
    ids_[r].push_back(id);
  }
  for (int r = 0; r < 2; ++r) {
    if (ids_[r].empty()) continue;
    const std::vector<int> actions = (r == 0 ? pursuit_ : *bait_).Act(obs_[r]);
    for (std::size_t k = 0; k < ids_[r].size(); ++k) controls[ids_[r][k]] = sim::ActionControls(actions[k]);
  }
}

}  // namespace wingman::rl
