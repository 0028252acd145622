// An engagement as agent-based RL sees it (PettingZoo's parallel model): every
// live red UAV is an agent that observes its target, acts once per decision and is
// rewarded as its role; the blue team flies a policy. The Python package
// (src/python) is a thin layer over this class. No LibTorch here.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sim/engagement.h"
#include "sim/observation.h"
#include "sim/policy.h"
#include "sim/recording.h"
#include "sim/reward.h"
#include "sim/scenario.h"
#include "team/allocation.h"

namespace wingman::rl {

struct AgentEnvConfig {
  sim::Scenario scenario{1, 1};
  double time_limit_s = 300.0;
  // Set: every red UAV has this role and observes its nearest live opponent (the duel,
  // and what `pursuit:PATH` / `bait:PATH` fly). Unset: roles and targets from the
  // allocator, re-allocated as in evaluation (paper Table I), or with `roles` false
  // every red a pursuer of its nearest blue (what `team` flies).
  std::optional<sim::Role> fixed_role;
  bool roles = true;
  bool record = false;  // keep a sim::Recording for the replay writers
  // what each agent observes: the paper's 13 numbers, or a wider preset (the model's)
  sim::ObservationPreset preset = sim::ObservationPreset::kPaper;
};

class AgentEnv {
 public:
  /// `blue` flies the blue team; the environment owns it. Throws std::invalid_argument
  /// for a time limit outside (0, sim::kMaxTimeLimitS].
  AgentEnv(const sim::Model& model, AgentEnvConfig config, std::unique_ptr<sim::Policy> blue);
  AgentEnv(const AgentEnv&) = delete;  // the engagement points into recording_
  AgentEnv& operator=(const AgentEnv&) = delete;

  /// Starts an episode initialised from `seed`: the same engagement as
  /// `wingman simulate --seed seed`, with the blue policy reset as simulate resets it.
  void Reset(std::uint64_t seed);

  /// The red UAV ids that act at the next Step (live ones), ascending.
  const std::vector<int>& agents() const { return agents_; }
  /// The red UAV ids of the scenario, ascending (PettingZoo's possible_agents).
  const std::vector<int>& possible_agents() const { return possible_agents_; }
  /// What red UAV `id` observes now, its role and target (-1: none). After the step
  /// that ended its game (its removal, or the episode's end), its last observation
  /// (against the target it flew at, as they ended, altitudes clipped to the
  /// observation's bounds) with that role and target; zeros
  /// and none from the next step on.
  std::span<const float> observation(int id) const {
    return std::span<const float>(views_.at(Index(id)).obs).first(observation_size());
  }
  /// How many numbers an observation holds: sim::ObservationSize(config.preset).
  std::size_t observation_size() const { return static_cast<std::size_t>(sim::ObservationSize(config_.preset)); }
  std::optional<sim::Role> role(int id) const { return views_.at(Index(id)).role; }
  int target(int id) const { return views_.at(Index(id)).target; }

  struct StepResult {
    std::vector<float> reward;             // by red index (possible_agents order)
    std::vector<std::uint8_t> terminated;  // removed this step, or the game ended by elimination
    std::vector<std::uint8_t> truncated;   // the time limit ended the game with it alive
    bool done = false;                     // the engagement is over: Reset before the next Step
  };
  /// One decision period: `actions[k]` for red possible_agents()[k], an action index
  /// in [0, 15) for every agent and -1 for every other. Throws std::invalid_argument
  /// (naming the UAV and what was expected) for a missing, extra or out-of-range action
  /// and std::logic_error after the episode ended, leaving the state unchanged;
  /// std::runtime_error when the simulator hit a numerical fault (the episode is over).
  const StepResult& Step(std::span<const int> actions);

  const sim::Engagement& engagement() const { return *engagement_; }
  bool done() const { return engagement_->done(); }
  std::uint64_t seed() const { return seed_; }
  /// The episode so far (empty unless config.record).
  const sim::Recording& recording() const { return recording_; }
  const AgentEnvConfig& config() const { return config_; }
  const sim::Model& model() const { return *model_; }

 private:
  struct View {
    std::array<float, sim::kMaxObservationSize> obs{};
    std::optional<sim::Role> role;
    int target = -1;
  };
  std::size_t Index(int id) const;  // red id -> index into possible_agents_; throws std::out_of_range
  void Decide();                    // assignment, observations and labels for the next decision

  const sim::Model* model_;
  AgentEnvConfig config_;
  std::unique_ptr<sim::Policy> blue_;
  std::unique_ptr<sim::Engagement> engagement_;
  std::uint64_t seed_ = 0;
  team::Allocator allocator_;
  team::Assignment assignment_;
  team::ObservationsByRole observed_;
  std::vector<int> possible_agents_;
  std::vector<int> agents_;
  std::vector<View> views_;  // by red index
  std::vector<sim::Controls> controls_;
  StepResult result_;
  sim::Recording recording_;
};

}  // namespace wingman::rl
