// The multi-UAV training environment (paper V-C): an N v M engagement against
// the matrix-game blue team. Red roles are fixed at initialisation by the
// allocator and targets re-allocated as in evaluation; the red UAVs of the
// trained role are the learners (or only one of them, the paper's literal "one
// agent in training status"), the others fly the frozen partner policy.
// No LibTorch here.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <optional>

#include "rl/duel_env.h"
#include "rl/shield_teacher.h"
#include "rl/training_env.h"
#include "sim/engagement.h"
#include "sim/policy.h"
#include "sim/scenario.h"
#include "sim/shield.h"
#include "team/allocation.h"

namespace wingman::rl {

struct TeamEnvOptions {
  /// Roles fixed at the first allocation, targets re-allocated (the paper's
  /// training); kTableI re-allocates the roles as evaluation does; kNearestPursuit
  /// has no roles (every red pursues its nearest blue, as `team` does).
  team::AllocationMode allocation = team::AllocationMode::kRolesFixedAtStart;
  /// Only the lowest-id UAV of the trained role at the episode's first
  /// allocation learns; the trained role's others are fellows (frozen).
  bool single_learner = false;
  /// What each role's network observes (by role index).
  team::RolePresets presets = team::kPaperPresets;
  /// Every red UAV flies behind the safety shield, as a `+shield` team does in
  /// evaluation (pursuers first, then baits, each in id order).
  bool shield = false;
  /// With shield: what its refusals teach and how it leaves (ShieldTeacher).
  config::TeacherConfig teacher;
};

class TeamEnv final : public TrainingEnv {
 public:
  /// Episode k draws its scenario from `scenarios` and is initialised from
  /// DeriveSeed(seed, k). Throws std::invalid_argument if `scenarios` is empty.
  TeamEnv(const sim::Model& model, Role trained, std::vector<sim::Scenario> scenarios, double time_limit_s,
          std::uint64_t seed, const TeamEnvOptions& options = {});

  void Observe(std::vector<float>& learners, std::vector<float>& partners, std::vector<float>& fellows) const override;
  /// A learner's transition is terminal when it or the target it observed is
  /// removed (its 1v1 game against that target is over, as in the duel). The
  /// episode ends with the engagement, or early once no learner is left.
  EpisodeStep Step(const Proposals& proposals, std::vector<Transition>& transitions) override;
  using TrainingEnv::Step;
  void SetShieldProbability(double p) override {
    if (teacher_) teacher_->set_probability(p);
  }

  const sim::Engagement& engagement() const { return *engagement_; }
  /// UAV ids of the learners, partners and fellows, in Observe's order.
  const std::vector<int>& learners() const { return learner_ids_; }
  const std::vector<int>& partners() const { return observed_.ids[1 - static_cast<int>(trained_)]; }
  const std::vector<int>& fellows() const { return fellow_ids_; }
  const team::Assignment& assignment() const { return assignment_; }

 private:
  void Reset();
  void Allocate();                          // the assignment, and who observes what, for this decision
  void Shield(const Proposals& proposals);  // flown_ from the proposals, behind shield_ (set)

  const sim::Model* model_;
  Role trained_;
  std::vector<sim::Scenario> scenarios_;
  double time_limit_s_;
  std::uint64_t seed_;
  TeamEnvOptions options_;
  int designated_ = -1;  // single_learner: this episode's learner
  std::int64_t episode_ = 0;
  double episode_reward_ = 0.0;
  int learners_at_start_ = 0;
  std::unique_ptr<sim::Engagement> engagement_;
  std::unique_ptr<sim::Policy> blue_;
  team::Allocator allocator_;
  team::Assignment assignment_;
  team::ObservationsByRole observed_;
  std::vector<int> learner_ids_, fellow_ids_;  // the trained role's, split
  std::vector<float> learner_obs_, fellow_obs_;
  std::vector<sim::Controls> controls_;
  std::unique_ptr<sim::SafetyShield> shield_;               // null: unshielded
  std::vector<int> chosen_;                                 // by UAV id, this decision (the shield's teammates)
  std::vector<int> flown_[3];                               // the actions flown: learners, partners, fellows
  std::optional<ShieldTeacher> teacher_;                    // with shield_
  std::vector<ShieldTeacher::Decision> learner_decisions_;  // this decision's, by learner
};

}  // namespace wingman::rl
