// The safety shield as a teacher in training (beyond the paper; docs/MODEL.md
// §18, docs/experiments/shield-teacher.md). It flies the proposals it allows and
// refuses the others as a `+shield` policy does, and turns every refusal into a
// lesson: the refused proposal's own transition, ending as the shield predicts
// (Alshiekh et al. 2018, the punishment variant), and the refusal named on the
// flown one for the learner's large-margin loss. It can also leave: each red
// flies an episode behind it with a probability that falls over the stage
// (teacher.anneal_fraction), and still watch a learner flying alone
// (teacher.shadow, DAgger). No LibTorch here.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "config/learner.h"
#include "rl/replay.h"
#include "sim/engagement.h"
#include "sim/reward.h"
#include "sim/shield.h"

namespace wingman::rl {

using Role = sim::Role;

/// How often the shield overrode the learners' proposals.
struct ShieldCounts {
  std::int64_t decisions = 0;  // learner decisions flown behind the shield
  std::int64_t overrides = 0;  // of which the shield refused the proposal
};

class ShieldTeacher {
 public:
  ShieldTeacher(const sim::Model& model, Role role, const config::TeacherConfig& config);

  /// Probability that a red flies the next episodes behind the shield (annealing).
  void set_probability(double p) { probability_ = p; }
  /// Draws, for an episode from `episode_seed`, which of `uavs` UAVs fly behind the
  /// shield (every one at probability 1, without drawing) and clears the counts.
  void StartEpisode(std::uint64_t episode_seed, int uavs);
  bool Shielded(int id) const { return shielded_[static_cast<std::size_t>(id)] != 0; }

  /// What UAV `id` flies when it proposed `proposed` (a shield prepared on this
  /// state; `q` ranks the alternatives, may be empty).
  struct Decision {
    int flown = 0;
    int refused = -1;                               // the proposal, when the shield refused (or would have refused) it
    sim::ThreatKind kind = sim::ThreatKind::kNone;  // what the shield predicted for it
    int preferred = -1;                             // the shield's choice where it refused
    // with label_every_decision: the shield's choice for the network's own ranking
    // (`q`, not an exploring proposal), whether or not it refused
    int label = -1;
  };
  Decision Decide(sim::SafetyShield& shield, const sim::Engagement& engagement, int id, int proposed,
                  std::span<const float> q, std::span<const int> chosen);
  /// The same for a learner flying alone (teacher.shadow): the proposal is flown,
  /// and the refusal the shield would have made is named.
  Decision Watch(sim::SafetyShield& shield, const sim::Engagement& engagement, int id, int proposed,
                 std::span<const float> q, std::span<const int> chosen);
  bool Watches() const { return config_.shadow; }
  /// Counts a learner's decision (the trained UAVs' only).
  void Count(const Decision& d) {
    ++counts_.decisions;
    counts_.overrides += d.refused >= 0 ? 1 : 0;
  }
  /// Appends the lesson of a refused decision seen from `obs` (teacher.lesson on):
  /// the proposal's transition, terminal, with the predicted outcome's reward.
  void Teach(const Decision& d, const ObservationRow& obs, std::vector<Transition>& transitions) const;
  /// The reward the lesson of a refusal of this kind carries.
  float LessonReward(sim::ThreatKind kind) const;

  const ShieldCounts& counts() const { return counts_; }

 private:
  Role role_;
  config::TeacherConfig config_;
  double r_intercepted_, r_punish_;
  double probability_ = 1.0;
  std::vector<std::uint8_t> shielded_;
  ShieldCounts counts_;
};

/// P(a red flies an episode behind the shield) at env step `steps` of a stage of
/// `stage_steps`: 1 without annealing, else max(0, 1 - steps / (fraction stage_steps)).
double ShieldProbability(const config::TeacherConfig& config, std::int64_t steps, std::int64_t stage_steps);

}  // namespace wingman::rl
