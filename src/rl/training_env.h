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
  /// Appends the observation of every learner (kObservationSize floats each),
  /// then of every partner, in a fixed order that Step's actions follow.
  virtual void Observe(std::vector<float>& learners, std::vector<float>& partners) const = 0;
  /// Flies one decision period; appends one transition per learner; when the
  /// episode ends the environment starts the next one itself.
  virtual EpisodeStep Step(std::span<const int> learner_actions, std::span<const int> partner_actions,
                           std::vector<Transition>& transitions) = 0;
};

}  // namespace wingman::rl
