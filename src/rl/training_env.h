// What the MEADDQN actor steps: an environment in which some red UAVs fly the
// policy being trained (the learners) and others a frozen partner policy.
// No LibTorch here: the actor runs the networks and hands in the actions.
#pragma once

#include <algorithm>
#include <array>
#include <limits>
#include <span>
#include <vector>

#include "rl/replay.h"
#include "sim/events.h"
#include "sim/shield.h"

namespace wingman::rl {

/// How one decision period ended for the episode as a whole.
struct EpisodeStep {
  bool done = false;  // the next Observe sees a new episode
  sim::Outcome outcome = sim::Outcome::kOngoing;
  double episode_reward = 0.0;  // so far, per learner UAV, including this step
  /// Behind a training shield: the episode's learner decisions and overrides so
  /// far (when done, the whole episode's).
  std::int64_t shield_decisions = 0, shield_overrides = 0;
};

/// What the actor's networks chose for one decision, in Observe's order: the
/// actions (the learners' after exploration) and, optionally, each row's 15
/// Q-values (empty: not given), by which a shielded environment ranks the actions
/// its shield allows.
struct Proposals {
  std::span<const int> learner, partner, fellow;
  std::span<const float> learner_q, partner_q, fellow_q;
};

/// The action a UAV flies behind `shield` (prepared on `engagement`) when it
/// proposed `proposed`: the proposal when no action is less threatened, else the
/// shield's choice ranked by `q` (may be empty) as a `+shield` policy decides.
inline int ShieldedAction(sim::SafetyShield& shield, const sim::Engagement& engagement, int id, int proposed,
                          std::span<const float> q, std::span<const int> chosen) {
  std::array<float, sim::kActionCount> preference{};
  if (q.size() == preference.size()) std::copy(q.begin(), q.end(), preference.begin());
  preference[proposed] = std::numeric_limits<float>::infinity();
  return shield.Decide(engagement, id, preference, chosen);
}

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
  /// Flies one decision period; appends one transition per learner (holding the
  /// action flown, which behind a training shield may differ from the proposal);
  /// when the episode ends the environment starts the next one itself.
  virtual EpisodeStep Step(const Proposals& proposals, std::vector<Transition>& transitions) = 0;
  /// Behind a training shield: the probability that a red flies the episodes
  /// that start from now on behind it (teacher.anneal_fraction); 1 by default.
  virtual void SetShieldProbability(double /*p*/) {}
  /// The same, with no Q-values given.
  EpisodeStep Step(std::span<const int> learner_actions, std::span<const int> partner_actions,
                   std::span<const int> fellow_actions, std::vector<Transition>& transitions) {
    return Step(Proposals{learner_actions, partner_actions, fellow_actions, {}, {}, {}}, transitions);
  }
};

}  // namespace wingman::rl
