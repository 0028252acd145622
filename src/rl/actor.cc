#include "rl/actor.h"

#include <algorithm>
#include <optional>

#include <ATen/Parallel.h>
#include <torch/torch.h>

#include "config/learner.h"
#include "rl/dense_mlp.h"
#include "rl/duel_env.h"
#include "rl/model_io.h"
#include "rl/team_env.h"
#include "sim/actions.h"
#include "sim/observation.h"

namespace wingman::rl {

namespace {

// Greedy actions of `network` (none: no rows) for the rows of `obs`.
void Greedy(const std::optional<DenseMlp>& network, const std::vector<float>& obs, std::vector<float>& q,
            std::vector<int>& actions) {
  if (!network) {
    actions.clear();
    return;
  }
  GreedyActions(*network, obs, obs.size() / network->inputs(), q, actions);
}

// How the training engagement allocates roles and targets (schedule.multi_roles).
team::AllocationMode TrainingAllocation(config::MultiRoles roles) {
  switch (roles) {
    case config::MultiRoles::kNone:
      return team::AllocationMode::kNearestPursuit;
    case config::MultiRoles::kReallocated:
      return team::AllocationMode::kTableI;
    case config::MultiRoles::kFixed:
      break;
  }
  return team::AllocationMode::kRolesFixedAtStart;
}

std::optional<DenseMlp> DenseOf(const QNetwork& network) {
  if (network.is_empty()) return std::nullopt;
  return DenseMlp(WeightsOf(network, "actor"));
}

}  // namespace

PublishedWeights::PublishedWeights(const QNetwork& initial)
    : weights_(initial->inputs(), initial->hidden(), initial->actions()) {
  CopyParameters(initial, weights_);
}

void PublishedWeights::Publish(const QNetwork& from) {
  const std::lock_guard lock(mutex_);
  CopyParameters(from, weights_);
  ++version_;
}

bool PublishedWeights::CopyIfNewer(std::int64_t& version, QNetwork& into) {
  const std::lock_guard lock(mutex_);
  if (version == version_) return false;
  CopyParameters(weights_, into);
  version = version_;
  return true;
}

Actor::Actor(const config::Settings& settings, const StageSpec& stage, EnvSlice slice, std::uint64_t seed,
             FrozenNetworks frozen)
    : config_(&settings.learner),
      teacher_(&settings.schedule.teacher),
      stage_steps_(stage.env_steps),
      slice_(slice),
      net_(sim::ObservationSize(settings.learner.observation), settings.learner.hidden, sim::kActionCount),
      // each slice explores with its own stream; the first slice's is the one-process actor's
      rng_(slice.first == 0 ? sim::DeriveSeed(seed, 99) : sim::DeriveSeed(sim::DeriveSeed(seed, 99), slice.first)),
      learner_end_(slice.count),
      partner_end_(slice.count),
      fellow_end_(slice.count),
      partner_dense_(DenseOf(frozen.partner)),
      fellow_dense_(DenseOf(frozen.fellow)) {
  const config::ScheduleConfig& sc = settings.schedule;
  // each role observes what its network was made for: the learner the config's
  // preset, the frozen partner the one its model file's width says
  TeamEnvOptions team;
  team.allocation = TrainingAllocation(sc.multi_roles);
  team.single_learner = fellow_dense_.has_value();
  team.shield = sc.shield;
  team.teacher = sc.teacher;
  team.teacher.label_every_decision = settings.learner.loss == config::Loss::kImitation;
  team.presets[static_cast<int>(stage.role)] = settings.learner.observation;
  team.presets[1 - static_cast<int>(stage.role)] =
      partner_dense_ ? sim::PresetOfSize(partner_dense_->inputs()).value() : sim::ObservationPreset::kPaper;
  DuelOptions duel;
  duel.scripted_share = sc.matrix_scripted_share;
  if (stage.opponent == Opponent::kMatrix) {  // the pool flies only in the matrix stages
    duel.self_play_share = sc.self_play_share;
    duel.self_play_models.assign(sc.self_play_models.begin(), sc.self_play_models.end());
  }
  duel.preset = settings.learner.observation;
  duel.shield = sc.shield;
  duel.teacher = sc.teacher;
  duel.teacher.label_every_decision = settings.learner.loss == config::Loss::kImitation;
  for (int i = slice.first; i < slice.first + slice.count; ++i) {
    const std::uint64_t env_seed = sim::DeriveSeed(seed, 100 + i);
    if (!stage.scenarios.empty())
      envs_.push_back(std::make_unique<TeamEnv>(settings.model, stage.role, stage.scenarios, sc.episode_time_limit_s,
                                                env_seed, team));
    else
      envs_.push_back(std::make_unique<DuelEnv>(settings.model, stage.role, stage.opponent, sc.episode_time_limit_s,
                                                env_seed, duel));
    ladder_.push_back(EnvironmentEpsilon(*config_, i, slice.total));
  }
}

double Actor::Epsilon(int env, std::int64_t steps) const {
  // MEADDQN's ladder over the job's environments; the others decay linearly on
  // every rank (one environment each), as they do in one process
  if (config::UsesManyEnvs(config_->algorithm) && slice_.total > 1) return ladder_[env];
  // single-environment algorithms: linear decay over the stage's first fraction
  const config::LearnerConfig& c = *config_;
  const double frac = std::min(
      1.0, static_cast<double>(steps) / (c.single_env_epsilon_decay_fraction * static_cast<double>(stage_steps_)));
  return c.single_env_epsilon_start + frac * (c.single_env_epsilon_end - c.single_env_epsilon_start);
}

void Actor::Step(std::int64_t steps, TransitionSink& sink, std::vector<EpisodeRecord>& finished) {
  const int n = environments();
  learner_obs_.clear();
  partner_obs_.clear();
  fellow_obs_.clear();
  for (int i = 0; i < n; ++i) {
    envs_[i]->Observe(learner_obs_, partner_obs_, fellow_obs_);
    learner_end_[i] = learner_obs_.size() / net_->inputs();
    partner_end_[i] = partner_dense_ ? partner_obs_.size() / partner_dense_->inputs() : 0;
    fellow_end_[i] = fellow_dense_ ? fellow_obs_.size() / fellow_dense_->inputs() : 0;
  }
  if (!dense_) dense_ = DenseOf(net_);
  Greedy(dense_, learner_obs_, learner_q_, learner_actions_);
  Greedy(partner_dense_, partner_obs_, partner_q_, partner_actions_);
  Greedy(fellow_dense_, fellow_obs_, fellow_q_, fellow_actions_);
  transitions_.clear();
  const double shielded = ShieldProbability(*teacher_, steps, stage_steps_);
  std::size_t l0 = 0, p0 = 0, f0 = 0;
  for (int i = 0; i < n; ++i) {
    const double e = Epsilon(i, steps);
    for (std::size_t k = l0; k < learner_end_[i]; ++k)
      if (rng_.Uniform01() < e) learner_actions_[k] = static_cast<int>(rng_.UniformInt(sim::kActionCount));
    constexpr std::size_t w = sim::kActionCount;
    const Proposals proposals{std::span<const int>(learner_actions_).subspan(l0, learner_end_[i] - l0),
                              std::span<const int>(partner_actions_).subspan(p0, partner_end_[i] - p0),
                              std::span<const int>(fellow_actions_).subspan(f0, fellow_end_[i] - f0),
                              std::span<const float>(learner_q_).subspan(l0 * w, (learner_end_[i] - l0) * w),
                              std::span<const float>(partner_q_).subspan(p0 * w, (partner_end_[i] - p0) * w),
                              std::span<const float>(fellow_q_).subspan(f0 * w, (fellow_end_[i] - f0) * w)};
    envs_[i]->SetShieldProbability(shielded);
    const EpisodeStep r = envs_[i]->Step(proposals, transitions_);
    l0 = learner_end_[i];
    p0 = partner_end_[i];
    f0 = fellow_end_[i];
    const int global = slice_.first + i;
    if (r.done)
      finished.push_back(
          {steps + global + 1, global, r.episode_reward, r.outcome, e, r.shield_decisions, r.shield_overrides});
  }
  sink.Add(transitions_);
}

void RunActor(const config::Settings& settings, const StageSpec& stage, EnvSlice slice, std::uint64_t seed,
              FrozenNetworks frozen, std::int64_t start_steps, RateLimiter& limiter, TransitionSink& sink,
              WeightSource& weights) {
  try {
    at::init_num_threads();
    torch::set_num_threads(1);
    torch::NoGradGuard no_grad;
    Actor actor(settings, stage, slice, seed, std::move(frozen));
    std::vector<EpisodeRecord> finished;
    for (std::int64_t steps = start_steps; steps < stage.env_steps;) {
      if (!limiter.WaitToAct()) break;
      actor.Refresh(weights);
      finished.clear();
      actor.Step(steps, sink, finished);
      steps += slice.total;
      limiter.Inserted(steps, finished);
    }
    limiter.ActorDone(nullptr);
  } catch (...) {  // handed to the learner's thread, which stops and rethrows it
    limiter.ActorDone(std::current_exception());
  }
}

}  // namespace wingman::rl
