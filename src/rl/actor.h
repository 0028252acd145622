// The MEADDQN actor: N training environments stepped together, one batched greedy
// forward pass per network per step (rl::DenseMlp), Ape-X's per-environment
// exploration ladder.
// It reads weights from a WeightSource and writes transitions to a TransitionSink,
// so an in-process buffer, another rank or a service can stand on either side.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <vector>

#include "config/config.h"
#include "rl/dense_mlp.h"
#include "rl/q_network.h"
#include "rl/rate_limiter.h"
#include "rl/trainer.h"
#include "rl/training_env.h"
#include "sim/rng.h"

namespace wingman::rl {

/// Where the actor's weights come from.
class WeightSource {
 public:
  virtual ~WeightSource() = default;
  /// Copies the newest weights into `into` when they are newer than `version`
  /// (then updated); returns whether it copied.
  virtual bool CopyIfNewer(std::int64_t& version, QNetwork& into) = 0;
};

/// The learner's weights as the in-process actor reads them: published every few updates.
class PublishedWeights final : public WeightSource {
 public:
  explicit PublishedWeights(const QNetwork& initial);
  void Publish(const QNetwork& from);
  bool CopyIfNewer(std::int64_t& version, QNetwork& into) override;

 private:
  std::mutex mutex_;
  QNetwork weights_;
  std::int64_t version_ = 0;
};

/// The environments one actor steps, of all the job's: `count` of them from
/// global index `first`, of `total` (Ape-X's ladder and the seeds span them all).
struct EnvSlice {
  int first = 0;
  int count = 1;
  int total = 1;
  static EnvSlice All(int n) { return {0, n, n}; }
};

/// The frozen networks of a multi-UAV stage (null in a 1v1 stage): the other
/// role's, and, with schedule.multi_single_learner, the trained role's starting
/// network that its fellows fly.
struct FrozenNetworks {
  QNetwork partner{nullptr};
  QNetwork fellow{nullptr};
};

class Actor {
 public:
  /// The stage's environments of `slice` (TeamEnv for multi-UAV stages, DuelEnv
  /// otherwise), seeded from `seed` and their global index; `frozen` flies the
  /// UAVs that do not learn.
  Actor(const config::Settings& settings, const StageSpec& stage, EnvSlice slice, std::uint64_t seed,
        FrozenNetworks frozen);
  /// One decision of every environment, `steps` environment steps (of the whole
  /// job: every slice steps in parallel) into the stage:
  /// exploration, then the environments' transitions into `sink` and the episodes
  /// that finished into `finished`.
  void Step(std::int64_t steps, TransitionSink& sink, std::vector<EpisodeRecord>& finished);
  /// Takes the newest weights from `source` if there are newer ones.
  void Refresh(WeightSource& source) {
    if (source.CopyIfNewer(version_, net_)) dense_.reset();  // repacked at the next step
  }
  int environments() const { return static_cast<int>(envs_.size()); }

 private:
  double Epsilon(int env, std::int64_t steps) const;

  const config::LearnerConfig* config_;
  const config::TeacherConfig* teacher_;
  std::int64_t stage_steps_;
  EnvSlice slice_;
  QNetwork net_;
  std::int64_t version_ = -1;
  std::vector<std::unique_ptr<TrainingEnv>> envs_;
  std::vector<double> ladder_;  // per-environment epsilon (several environments)
  sim::Rng rng_;
  std::vector<float> learner_obs_, partner_obs_, fellow_obs_;
  std::vector<std::size_t> learner_end_, partner_end_, fellow_end_;  // per env, in rows
  std::vector<int> learner_actions_, partner_actions_, fellow_actions_;
  std::vector<Transition> transitions_;
  // the networks as the greedy choice flies them (rl::DenseMlp, several times
  // LibTorch's speed at a few rows): the learner's repacked after each refresh;
  // the frozen ones (none in a 1v1 stage) packed once
  std::optional<DenseMlp> dense_, partner_dense_, fellow_dense_;
  std::vector<float> learner_q_, partner_q_, fellow_q_;  // the greedy pass's Q-values, for a training shield
};

/// The actor's thread: builds the actor there (its LibTorch thread settings are
/// per thread) and steps it from `start_steps` to the stage's steps, counting
/// slice.total steps per decision, at the pace `limiter` allows; any exception
/// ends it and goes to the limiter.
void RunActor(const config::Settings& settings, const StageSpec& stage, EnvSlice slice, std::uint64_t seed,
              FrozenNetworks frozen, std::int64_t start_steps, RateLimiter& limiter, TransitionSink& sink,
              WeightSource& weights);

}  // namespace wingman::rl
