// The 1v1 training environment: one red learner (pursuit or bait role) against
// one blue opponent (a scripted target or the matrix game). No LibTorch here.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rl/shield_teacher.h"
#include "rl/training_env.h"
#include "sim/engagement.h"
#include "sim/observation.h"
#include "sim/policy.h"
#include "sim/reward.h"
#include "sim/rng.h"

namespace wingman::rl {

using Role = sim::Role;
/// The blue side in 1v1 training; kMixed draws straight, circle or random per episode.
enum class Opponent { kStraight, kCircle, kRandom, kMixed, kMatrix };

const char* RoleName(Role role);
Role ParseRole(const std::string& name);  // throws std::invalid_argument
const char* OpponentName(Opponent opponent);
Opponent ParseOpponent(const std::string& name);  // throws std::invalid_argument

/// The learner's reward for one decision period.
float StepReward(Role role, const sim::Engagement& engagement, int uav, int target);

/// How a duel draws its opponent and what its learner observes.
struct DuelOptions {
  /// Against the matrix game: this share of the episodes is flown against a
  /// scripted target instead (drawn as the mixed stage draws).
  double scripted_share = 0.0;
  /// Against the matrix game: of the episodes not scripted, this share is flown
  /// against one of `self_play_models` (trained red policies flying blue, drawn
  /// uniformly): the self-play opponent pool.
  double self_play_share = 0.0;
  std::vector<std::filesystem::path> self_play_models;
  /// What the TrainingEnv side observes (extended: the paper's 13 and two empty
  /// blocks, a duel having no other opponent and no teammate).
  sim::ObservationPreset preset = sim::ObservationPreset::kPaper;
  /// Step flies the learner behind the safety shield, as `pursuit:PATH+shield` /
  /// `bait:PATH+shield` do in evaluation (Act flies the action it is given).
  bool shield = false;
  /// With shield: what its refusals teach and how it leaves (ShieldTeacher).
  config::TeacherConfig teacher;
};

class DuelEnv final : public TrainingEnv {
 public:
  /// Episode k is initialised from DeriveSeed(seed, k). Throws ModelError for a
  /// self-play model that cannot be loaded.
  DuelEnv(const sim::Model& model, Role role, Opponent opponent, double time_limit_s, std::uint64_t seed,
          const DuelOptions& options = {});
  ~DuelEnv() override;

  struct StepResult {
    float reward = 0.0f;
    bool terminal = false;  // the engagement ended by a removal: no bootstrap
    bool done = false;      // terminal or time limit; the next Act starts a new episode
    sim::Outcome outcome = sim::Outcome::kOngoing;
    double episode_reward = 0.0;  // so far, including this step
  };

  /// The learner's observation now (red 0 looking at blue 0).
  const sim::Observation& observation() const { return observation_; }
  /// Flies one decision period with the learner on `action`; when the episode
  /// ends, the environment resets itself and observation() is the new start.
  /// `next_observation` receives the observation after the step, before any reset.
  StepResult Act(int action, sim::Observation& next_observation);

  /// TrainingEnv: the one learner, no partners and no fellows.
  void Observe(std::vector<float>& learners, std::vector<float>& partners, std::vector<float>& fellows) const override;
  EpisodeStep Step(const Proposals& proposals, std::vector<Transition>& transitions) override;
  using TrainingEnv::Step;
  void SetShieldProbability(double p) override {
    if (teacher_) teacher_->set_probability(p);
  }

  const sim::Engagement& engagement() const { return *engagement_; }
  std::int64_t episodes_started() const { return episode_; }
  Opponent current_opponent() const { return current_; }
  /// Which self-play model flies blue this episode, -1 when none does.
  int self_play_now() const { return self_play_now_; }

 private:
  void Reset();

  const sim::Model* model_;
  Role role_;
  Opponent opponent_;
  Opponent current_;
  double time_limit_s_;
  std::uint64_t seed_;
  DuelOptions options_;
  int self_play_now_ = -1;
  std::int64_t episode_ = 0;
  double episode_reward_ = 0.0;
  std::unique_ptr<sim::Engagement> engagement_;
  std::unique_ptr<sim::Policy> blue_[4];                 // straight, circle, random, matrix
  std::vector<std::unique_ptr<sim::Policy>> self_play_;  // options_.self_play_models, loaded
  sim::Policy* blue_now_ = nullptr;
  std::vector<sim::Controls> controls_;
  sim::Observation observation_{};
  std::unique_ptr<sim::SafetyShield> shield_;  // null: unshielded
  std::optional<ShieldTeacher> teacher_;       // with shield_
};

}  // namespace wingman::rl
