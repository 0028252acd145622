// The red team policy of the paper's multi-role game: the allocator assigns
// roles and targets, each UAV observes its assigned target and flies the
// pursuit or the bait network (or, under AllocationMode::kExtend, the free fighter flies
// the drag manoeuvre of sim/evasion.h).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "rl/network_policy.h"
#include "sim/evasion.h"
#include "team/allocation.h"

namespace wingman::rl {

class TeamPolicy final : public sim::Policy {
 public:
  /// `mode`: how roles and targets are allocated (`bait_model` is read only when
  /// team::NeedsBaitModel(mode); under kExtend the free fighter flies a manoeuvre).
  /// `shield`: every UAV flies the best action the safety shield allows.
  TeamPolicy(const std::filesystem::path& pursuit_model, const std::filesystem::path& bait_model,
             team::AllocationMode mode, std::string spec, bool shield = false);
  std::string Name() const override { return spec_; }
  void Reset(const sim::Engagement& engagement, sim::Team team, std::uint64_t seed) override;
  void Decide(const sim::Engagement& engagement, sim::Team team, std::span<sim::Controls> controls) override;
  std::optional<sim::ShieldTally> ShieldCount() const override {
    return shield_ ? std::optional(shield_->tally()) : std::nullopt;
  }
  int AssignedTarget(int id) const override {
    return id >= 0 && id < static_cast<int>(assignment_.target.size()) ? assignment_.target[id] : -1;
  }
  std::optional<sim::Role> AssignedRole(int id) const override {
    if (id < 0 || id >= static_cast<int>(assignment_.role.size()) || assignment_.target[id] < 0) return std::nullopt;
    return assignment_.role[id];
  }
  /// The allocation behind the last decision.
  const team::Assignment& assignment() const { return assignment_; }

 private:
  // the drag manoeuvre's actions for the free fighters `ids` (through the shield when it is on)
  std::vector<int> FlyManoeuvre(const sim::Engagement& engagement, std::span<const int> ids);

  std::string spec_;
  NetworkPolicy pursuit_;
  std::unique_ptr<NetworkPolicy> bait_;  // absent unless team::NeedsBaitModel(mode)
  sim::Evasion evasion_;                 // kExtend's free fighter
  team::Allocator allocator_;
  team::Assignment assignment_;
  team::ObservationsByRole observed_;
  std::unique_ptr<sim::SafetyShield> shield_;  // null: pure policy
  std::vector<int> chosen_;                    // by UAV id, this decision (the shield's teammates)
};

}  // namespace wingman::rl
