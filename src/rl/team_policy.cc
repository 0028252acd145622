#include "rl/team_policy.h"

#include <array>

#include "sim/actions.h"

namespace wingman::rl {

namespace {

// A manoeuvre's scores as the shield's float preference (its -infinity stays -infinity).
std::array<float, sim::kActionCount> ToFloat(const sim::Scores& s) {
  std::array<float, sim::kActionCount> out{};
  for (int i = 0; i < sim::kActionCount; ++i) out[i] = static_cast<float>(s[i]);
  return out;
}

}  // namespace

TeamPolicy::TeamPolicy(const std::filesystem::path& pursuit_model, const std::filesystem::path& bait_model,
                       team::AllocationMode mode, std::string spec, bool shield)
    : spec_(std::move(spec)),
      pursuit_(pursuit_model, "pursuit"),
      allocator_(mode),
      shield_(shield ? std::make_unique<sim::SafetyShield>() : nullptr) {
  if (pursuit_.info().role != "pursuit")
    throw ModelError(pursuit_model.string() + ": holds a " + pursuit_.info().role + " policy, expected a pursuit one");
  if (team::NeedsBaitModel(mode)) {
    bait_ = std::make_unique<NetworkPolicy>(bait_model, "bait");
    if (bait_->info().role != "bait")
      throw ModelError(bait_model.string() + ": holds a " + bait_->info().role + " policy, expected a bait one");
  }
}

void TeamPolicy::Reset(const sim::Engagement&, sim::Team, std::uint64_t) {
  if (shield_) shield_->ResetTally();
  allocator_.Reset();
  assignment_ = {};
}

void TeamPolicy::Decide(const sim::Engagement& e, sim::Team team, std::span<sim::Controls> controls) {
  assignment_ = allocator_.Update(e, team);
  // without roles every UAV is a pursuer
  const team::RolePresets presets = {pursuit_.preset(), bait_ ? bait_->preset() : sim::ObservationPreset::kPaper};
  team::ObserveAssignedTargets(e, team, assignment_, observed_, presets);
  if (shield_) shield_->Prepare(e);
  chosen_.assign(e.uav_count(), -1);
  for (int r = 0; r < 2; ++r) {  // pursuers decide first, so the shield's baits give way to them
    if (observed_.ids[r].empty()) continue;
    const std::vector<int> actions =
        r == 1 && !bait_
            ? FlyManoeuvre(e, observed_.ids[r])
            : (r == 0 ? pursuit_ : *bait_).ActFor(e, observed_.ids[r], observed_.obs[r], shield_.get(), chosen_);
    for (std::size_t k = 0; k < observed_.ids[r].size(); ++k)
      controls[observed_.ids[r][k]] = sim::ActionControls(actions[k]);
  }
}

std::vector<int> TeamPolicy::FlyManoeuvre(const sim::Engagement& e, std::span<const int> ids) {
  std::vector<int> actions(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const int id = ids[k];
    const sim::Scores& s = evasion_.Score(e, id);
    // the shield ranks the manoeuvre's scores as it ranks a network's Q-values
    actions[k] = shield_ ? shield_->Decide(e, id, ToFloat(s), chosen_) : sim::BestAction(s);
    chosen_[id] = actions[k];
  }
  return actions;
}

}  // namespace wingman::rl
