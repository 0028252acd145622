// What the MEADDQN actor steps: an environment in which some red UAVs fly the
// policy being trained (the learners) and others a frozen partner policy.
// No LibTorch here: the actor runs the networks and hands in the actions.
#pragma once

#include <span>
#include <vector>

#include "rl/replay.h"
#include "sim/events.h"

namespace wingman::rl {

/// How one decision period ended for the episode as a whole.
struct EpisodeStep {
  bool done = false;  // the next Observe sees a new episode
  sim::Outcome outcome = sim::Outcome::kOngoing;
  double episode_reward = 0.0;  // so far, per learner UAV, including this step
};

class TrainingEnv {
 public:
  virtual ~TrainingEnv() = default;
  /// Appends the observations (each as wide as its network's preset) of every
  /// learner, of every partner (the other role's frozen network) and of every
  /// fellow (the trained role's UAVs that do not learn, flying the stage's
  /// starting network frozen: schedule.multi_single_learner), in a fixed order
  /// that Step's actions follow.
  virtual void Observe(std::vector<float>& learners, std::vector<float>& partners,
                       std::vector<float>& fellows) const = 0;
  /// Flies one decision period; appends one transition per learner; when the
  /// episode ends the environment starts the next one itself.
  virtual EpisodeStep Step(std::span<const int> learner_actions, std::span<const int> partner_actions,
                           std::span<const int> fellow_actions, std::vector<Transition>& transitions) = 0;
};

}  // namespace wingman::rl
