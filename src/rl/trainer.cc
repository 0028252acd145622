#include "rl/trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <exception>
#include <optional>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <utility>

#include <ATen/Parallel.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <torch/torch.h>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/plot.h"
#include "rl/actor.h"
#include "rl/compute_platform.h"
#include "rl/data_parallel.h"
#include "rl/learner.h"
#include "rl/model_io.h"
#include "rl/provenance.h"
#include "rl/rate_limiter.h"
#include "rl/replay.h"
#include "rl/stage_coordinator.h"
#include "rl/stage_files.h"
#include "rl/team_env.h"
#include "sim/actions.h"
#include "team/allocation.h"

namespace wingman::rl {

namespace fs = std::filesystem;

std::vector<StageSpec> OneVsOneSchedule(const config::ScheduleConfig& s) {
  std::vector<StageSpec> stages;
  for (Role role : {Role::kPursuit, Role::kBait}) {
    const std::string r = RoleName(role);
    stages.push_back({r + "-straight", role, Opponent::kStraight, s.basic_straight_steps, {}});
    stages.push_back({r + "-circle", role, Opponent::kCircle, s.basic_circle_steps, {}});
    stages.push_back({r + "-random", role, Opponent::kRandom, s.basic_random_steps, {}});
    stages.push_back({r + "-mixed", role, Opponent::kMixed, s.basic_mixed_steps, {}});
    stages.push_back({r + "-matrix", role, Opponent::kMatrix, s.matrix_steps, {}});
  }
  return stages;
}

namespace {

StageSpec MultiTurn(const config::ScheduleConfig& s, Role role, const std::string& name) {
  StageSpec turn{name, role, Opponent::kMatrix, s.multi_steps, {}};
  for (const sim::Scenario& c : s.multi_scenarios)
    if (role == Role::kPursuit || team::BaitCount(c.red_count, c.blue_count) > 0) turn.scenarios.push_back(c);
  if (turn.scenarios.empty())
    throw std::invalid_argument("schedule.multi_scenarios '" + sim::ScenarioListName(s.multi_scenarios) +
                                "' has no scenario with a bait (expected one with 2 or more UAVs a side)");
  return turn;
}

}  // namespace

std::vector<StageSpec> MultiSchedule(const config::ScheduleConfig& s) {
  std::vector<StageSpec> turns;
  for (std::int64_t round = 1; round <= s.multi_rounds; ++round)
    for (Role role : {Role::kPursuit, Role::kBait}) {
      if (role == Role::kBait && s.multi_roles == config::MultiRoles::kNone) continue;  // no bait to train
      turns.push_back(MultiTurn(s, role, fmt::format("multi-{}-{}", RoleName(role), round)));
    }
  return turns;
}

StageSpec FindStage(const std::string& name, const config::ScheduleConfig& schedule) {
  std::string names;
  for (const StageSpec& s : OneVsOneSchedule(schedule)) {
    if (s.name == name) return s;
    names += s.name + ", ";
  }
  for (Role role : {Role::kPursuit, Role::kBait})
    if (name == std::string("multi-") + RoleName(role)) return MultiTurn(schedule, role, name);
  throw std::invalid_argument("unknown stage '" + name + "': expected one of " + names +
                              "multi-pursuit, multi-bait or multi (the whole multi-UAV schedule)");
}

double EnvironmentEpsilon(const config::LearnerConfig& c, int i, int n) {
  if (n <= 1) return c.epsilon_base;
  return std::pow(c.epsilon_base, 1.0 + c.epsilon_exponent * i / (n - 1.0));
}

namespace {

using Clock = std::chrono::steady_clock;

/// What a checkpoint must have been written under to be resumed: every setting
/// but the snapshots' period (they do not touch learning, and checkpoints from
/// before the key resume), the stage, and the frozen partner of a multi-UAV turn.
std::string SettingsDigest(config::Settings settings, const StageSpec& stage, const StageOptions& options) {
  settings.schedule.snapshot_every_steps = 0;
  // with a single learner the starting model flies the fellows: as frozen as the partner
  const std::string fellows =
      settings.schedule.multi_single_learner ? "fellows = " + options.init_model.string() + "\n" : std::string();
  return Digest(config::ToToml(settings) + "\nstage = " + stage.name + "\npartner = " + options.partner_model.string() +
                "\n" + fellows);
}

// The mean reward and the win rate of the recent (reward, won) episodes; 0 for none.
std::pair<double, double> RecentMeans(const std::deque<std::pair<double, bool>>& recent) {
  if (recent.empty()) return {0.0, 0.0};
  double mean = 0.0, wins = 0.0;
  for (const auto& [r, won] : recent) {
    mean += r;
    wins += won ? 1.0 : 0.0;
  }
  const double n = static_cast<double>(recent.size());
  return {mean / n, wins / n};
}

// Rank 0's resume point on every rank, which then loads the checkpoint rank 0
// resumed from (left as it is until rank 0's next checkpoint, after the next
// update round).
void ShareResumePoint(dist::Communicator& comm, const fs::path& out, ResumePoint& start, Learner& learner) {
  dist::Packer p;
  for (double v : {start.resumed ? 1.0 : 0.0, static_cast<double>(start.env_steps), static_cast<double>(start.episodes),
                   start.wall_s, static_cast<double>(learner.updates())})
    p.Put(v);
  std::string bytes = p.bytes();
  comm.Broadcast(bytes);
  if (comm.root()) return;
  dist::Unpacker u(bytes);
  start.resumed = u.Double() != 0.0;
  start.env_steps = static_cast<std::int64_t>(u.Double());
  start.episodes = static_cast<std::int64_t>(u.Double());
  start.wall_s = u.Double();
  const auto updates = static_cast<std::int64_t>(u.Double());
  if (!start.resumed) return;
  learner.LoadCheckpoint(out / "checkpoint");
  learner.set_updates(updates);
}

// Where the stage starts: rank 0 resumes (repairing the checkpoint, cutting
// metrics.csv back) and the others read the same checkpoint's weights; a fresh
// stage starts from --init's model, or the config's seeded weights.
ResumePoint StartLearner(dist::Communicator& comm, const config::Settings& settings, const StageSpec& stage,
                         const StageOptions& options, const std::string& digest, Learner& learner) {
  ResumePoint start;
  if (options.resume && comm.root()) {
    // the checkpoint's settings as this build reads them: a build with more keys resumes an older one's run
    auto reread_digest = [&](const std::string& toml) {
      config::Settings written;
      config::ApplyToml(written, toml, "the checkpoint's config.toml");
      return SettingsDigest(written, stage, options);
    };
    start = Resume(
        options.out, stage.name, stage.env_steps, digest, config::FormatHidden(settings.learner.hidden),
        [&](const fs::path& dir, std::int64_t updates) {
          learner.LoadCheckpoint(dir);
          learner.set_updates(updates);
        },
        reread_digest);
  }
  if (comm.size() > 1 && options.resume) ShareResumePoint(comm, options.out, start, learner);
  if (!start.resumed && !options.init_model.empty()) {
    learner.InitFromModel(options.init_model);
    spdlog::info("{}: starting from {}", stage.name, options.init_model.string());
  }
  if (comm.size() > 1) CheckInStep(comm, WeightsChecksum(learner.online()), learner.updates());
  return start;
}

// The levers' settings that only make sense together, and the self-play pool's
// files, checked before anything is written (the actor's threads load them again).
void CheckLevers(const config::Settings& settings, const StageSpec& stage) {
  const config::ScheduleConfig& sc = settings.schedule;
  if (sc.self_play_models.empty() != (sc.self_play_share == 0.0)) {
    throw std::invalid_argument(fmt::format(
        "schedule.self_play_models and schedule.self_play_share: expected both set (a pool and a share above 0) or "
        "neither, got {} models and a share of {}",
        sc.self_play_models.size(), sc.self_play_share));
  }
  if (sc.multi_single_learner && sc.multi_roles == config::MultiRoles::kReallocated) {
    throw std::invalid_argument(
        "schedule.multi_single_learner with schedule.multi_roles = reallocated: expected fixed or none (a re-allocated "
        "role would take the single learner out of its role)");
  }
  if (sc.multi_roles == config::MultiRoles::kNone && !stage.scenarios.empty() && stage.role == Role::kBait) {
    throw std::invalid_argument(
        fmt::format("{}: schedule.multi_roles = none leaves no bait to train; expected a pursuit turn (multi-pursuit)",
                    stage.name));
  }
  const config::TeacherConfig& teacher = sc.teacher;
  const bool teaches = teacher.lesson || teacher.anneal_fraction > 0.0 || teacher.shadow ||
                       settings.learner.margin_loss_weight > 0.0 || settings.learner.loss == config::Loss::kImitation;
  if (teaches && !sc.shield) {
    throw std::invalid_argument(
        "teacher.lesson, teacher.anneal_fraction, teacher.shadow, learner.margin_loss_weight and learner.loss = "
        "imitation: expected schedule.shield = true (they teach from the training shield's choices)");
  }
  const bool imitates = settings.learner.loss == config::Loss::kImitation;
  if (teacher.shadow && (teacher.anneal_fraction == 0.0 || (settings.learner.margin_loss_weight == 0.0 && !imitates))) {
    throw std::invalid_argument(
        "teacher.shadow: expected teacher.anneal_fraction > 0 (a learner flying alone to watch) and "
        "learner.margin_loss_weight > 0 or learner.loss = imitation (the loss its labels feed)");
  }
  if (imitates && teacher.anneal_fraction > 0.0 && !teacher.shadow) {
    throw std::invalid_argument(
        "learner.loss = imitation with teacher.anneal_fraction > 0: expected teacher.shadow = true (a learner flying "
        "alone unwatched would have no labels)");
  }
  if (imitates && (teacher.lesson || settings.learner.margin_loss_weight > 0.0)) {
    throw std::invalid_argument(
        "learner.loss = imitation: expected teacher.lesson = false and learner.margin_loss_weight = 0 (they shape "
        "the TD loss, which imitation does not minimise)");
  }
  if (stage.opponent != Opponent::kMatrix || !stage.scenarios.empty()) return;
  for (const std::string& file : sc.self_play_models) {
    const Weights w = LoadWeights(file, kAnyObservationPreset, sim::kActionCount);
    if (w.info.role != "pursuit")
      throw ModelError(
          fmt::format("schedule.self_play_models: {} holds a {} policy, expected a pursuit one", file, w.info.role));
  }
}

// The frozen networks of a multi-UAV stage (none for a 1v1 stage): the other
// role's, and with a single learner the trained role's starting network, which
// the learner's fellows fly (widened like the learner if it observes less).
FrozenNetworks LoadFrozen(const config::Settings& settings, const StageSpec& stage, const StageOptions& options) {
  FrozenNetworks frozen;
  if (stage.scenarios.empty()) return frozen;
  if (settings.schedule.multi_roles != config::MultiRoles::kNone) {  // with no roles TrainStage names no partner
    const std::string expected = stage.role == Role::kPursuit ? "bait" : "pursuit";
    if (options.partner_model.empty())
      throw ModelError(
          fmt::format("{}: a multi-UAV stage needs the {} model the other role flies", stage.name, expected));
    ModelInfo info;
    frozen.partner = LoadModel(options.partner_model, &info);
    if (info.role != expected)
      throw ModelError(fmt::format("{}: holds a {} policy, expected a {} one for {}", options.partner_model.string(),
                                   info.role, expected, stage.name));
  }
  if (settings.schedule.multi_single_learner) {
    if (options.init_model.empty())
      throw ModelError(
          fmt::format("{}: schedule.multi_single_learner needs the model the stage starts from", stage.name));
    frozen.fellow = LoadModel(options.init_model);
    const std::int64_t inputs = sim::ObservationSize(settings.learner.observation);
    if (frozen.fellow->inputs() > inputs) {
      throw ModelError(fmt::format("{}: the model observes {} numbers but learner.observation = {} observes {}",
                                   options.init_model.string(), frozen.fellow->inputs(),
                                   sim::ObservationPresetName(settings.learner.observation), inputs));
    }
    if (frozen.fellow->inputs() < inputs) frozen.fellow = WidenInputs(frozen.fellow, inputs);
  }
  return frozen;
}

// The progress line every schedule.log_every_steps env steps (rank 0).
class ProgressLog {
 public:
  ProgressLog(const StageSpec& stage, std::int64_t every_steps, std::int64_t start_steps, std::int64_t start_updates)
      : stage_(stage),
        every_(every_steps),
        next_(start_steps + every_steps),
        last_steps_(start_steps),
        last_updates_(start_updates) {}

  /// Time the learner waited for the actor (counted once learning has started).
  void Waited(double seconds) { waited_s_ += seconds; }
  /// A finished episode's shield counts (behind a training shield).
  void Shielded(const EpisodeRecord& r) {
    shield_decisions_ += r.shield_decisions;
    shield_overrides_ += r.shield_overrides;
  }

  void Maybe(std::int64_t steps, std::int64_t updates, std::int64_t episodes,
             const std::deque<std::pair<double, bool>>& recent, double loss) {
    if (steps < next_) return;
    next_ += every_;
    const double dt = std::max(std::chrono::duration<double>(Clock::now() - last_time_).count(), 1e-9);
    const double steps_per_s = (steps - last_steps_) / dt, updates_per_s = (updates - last_updates_) / dt;
    const auto [mean, wins] = RecentMeans(recent);
    const double eta = (stage_.env_steps - steps) / std::max(steps_per_s, 1e-9);
    spdlog::info(
        "{}: {}/{} steps, {} episodes, mean reward {:.2f}, win rate {:.0f}% (last {}), "
        "{:.1f} updates/s, {:.0f} env steps/s, learner waited {:.0f}%, loss {:.4f}, ETA {:.0f} s",
        stage_.name, steps, stage_.env_steps, episodes, mean, 100.0 * wins, recent.size(), updates_per_s, steps_per_s,
        100.0 * waited_s_ / dt, loss, eta);
    if (shield_decisions_ > 0)
      spdlog::info("{}: the shield overrode {:.1f}% of {} learner decisions (episodes since the last line)",
                   stage_.name, 100.0 * static_cast<double>(shield_overrides_) / static_cast<double>(shield_decisions_),
                   shield_decisions_);
    shield_decisions_ = shield_overrides_ = 0;
    waited_s_ = 0.0;
    last_time_ = Clock::now();
    last_steps_ = steps;
    last_updates_ = updates;
  }

 private:
  const StageSpec& stage_;
  std::int64_t every_, next_, last_steps_, last_updates_;
  Clock::time_point last_time_ = Clock::now();
  double waited_s_ = 0.0;
  std::int64_t shield_decisions_ = 0, shield_overrides_ = 0;
};

// What a model saved after `result`'s counters records of its training.
std::string StageProvenanceJson(const config::Settings& settings, const StageSpec& stage, const StageOptions& options,
                                const StageResult& result, int ranks) {
  StageProvenance provenance;
  provenance.stage = stage.name;
  provenance.settings_toml = config::ToToml(settings);
  provenance.settings_digest = SettingsDigest(settings, stage, options);
  provenance.seed = settings.learner.seed;
  provenance.env_steps = result.env_steps;
  provenance.updates = result.updates;
  provenance.episodes = result.episodes;
  provenance.wall_s = result.wall_s;
  provenance.ranks = ranks;
  provenance.platform =
      CurrentPlatform(static_cast<int>(settings.learner.threads), settings.learner.gemm, settings.learner.precision)
          .Describe();
  provenance.init_model = options.init_model;
  provenance.partner_model = options.partner_model;
  return ProvenanceJson(provenance);
}

// A finished stage's files (rank 0): the reward plot, model.pt, config.toml, summary.json.
void WriteStageFiles(const config::Settings& settings, const StageSpec& stage, const StageOptions& options,
                     const StageResult& result, const QNetwork& online, int ranks) {
  const config::LearnerConfig& lc = settings.learner;
  PlotRewardCurve(options.out / "metrics.csv", options.out / "reward_curve.png", stage.name);
  SaveModel(online, RoleName(stage.role), result.model, StageProvenanceJson(settings, stage, options, result, ranks));
  io::WriteFileAtomically(options.out / "config.toml", config::ToToml(settings));
  nlohmann::ordered_json summary = {{"stage", stage.name},
                                    {"role", RoleName(stage.role)},
                                    {"opponent", OpponentName(stage.opponent)},
                                    {"algorithm", config::AlgorithmName(lc.algorithm)},
                                    {"hidden", config::FormatHidden(lc.hidden)},
                                    {"env_steps", result.env_steps},
                                    {"updates", result.updates},
                                    {"episodes", result.episodes},
                                    {"wall_s", result.wall_s},
                                    {"mean_reward_last100", result.mean_reward_last100},
                                    {"win_rate_last100", result.win_rate_last100},
                                    {"init_model", options.init_model.string()},
                                    {"partner_model", options.partner_model.string()},
                                    {"ranks", ranks}};
  if (!stage.scenarios.empty()) summary["scenarios"] = sim::ScenarioListName(stage.scenarios);
  io::WriteFileAtomically(options.out / "summary.json", summary.dump(2) + "\n");
}

}  // namespace

void PlotRewardCurve(const fs::path& metrics_csv, const fs::path& png, const std::string& title) {
  const std::vector<EpisodePoint> points = ReadMetrics(metrics_csv);
  std::vector<std::pair<double, double>> raw;
  for (const EpisodePoint& p : points) raw.emplace_back(p.step, p.reward);
  io::PlotSeries(png, title + ": episode reward", "environment steps", "episode reward",
                 {"episode", "mean of 50 episodes"}, {raw, MovingAverage(points, false, 50)});
}

namespace {

// A stage's options as it trains them, its settings checked first: with no roles
// no red flies the other role, so a partner named anyway is neither loaded nor
// recorded. Creates the stage's folder (rank 0) and sets the learner's threads.
StageOptions Prepared(const config::Settings& settings, const StageSpec& stage, const StageOptions& requested) {
  StageOptions options = requested;
  if (settings.schedule.multi_roles == config::MultiRoles::kNone) options.partner_model.clear();
  const int ranks = options.comm != nullptr ? options.comm->size() : 1;
  if (settings.learner.batch_size < ranks)
    throw std::invalid_argument(
        fmt::format("learner.batch_size {} does not split over {} ranks (expected at least one sample per rank)",
                    settings.learner.batch_size, ranks));
  CheckLevers(settings, stage);
  if (options.comm == nullptr || options.comm->root()) io::EnsureDirectory(options.out);
  at::init_num_threads();
  torch::set_num_threads(static_cast<int>(settings.learner.threads));
  return options;
}

// This rank's replay: its share of the capacity, so that the job's replay holds
// the last buffer_capacity transitions, as one process's does.
ReplayConfig ReplayFor(const config::LearnerConfig& lc, const dist::Communicator& comm) {
  ReplayConfig rc;
  rc.capacity =
      static_cast<std::size_t>(std::max<std::int64_t>(1, dist::ShareOf(lc.buffer_capacity, comm.rank(), comm.size())));
  rc.prioritized = config::UsesPer(lc.algorithm);
  rc.alpha = lc.per_alpha;
  rc.epsilon = lc.per_epsilon;
  rc.observation_size = sim::ObservationSize(lc.observation);
  return rc;
}

// Whatever ends the learner's loop (an error included) stops the actor and joins it.
struct JoinActorOnExit {
  RateLimiter& limiter;
  std::thread& thread;
  ~JoinActorOnExit() {
    limiter.Stop();
    if (thread.joinable()) thread.join();
  }
};

// One stage on this process (one rank of a data-parallel job): the actor on a
// thread of its own, the learner on the calling one, meeting the job's other
// ranks through a StageCoordinator.
class StageTrainer {
 public:
  StageTrainer(const config::Settings& settings, const StageSpec& stage, const StageOptions& requested)
      : settings_(settings),
        lc_(settings.learner),
        stage_(stage),
        options_(Prepared(settings, stage, requested)),
        comm_(options_.comm != nullptr ? *options_.comm : dist::Local()),
        batch_share_(dist::ShareOf(lc_.batch_size, comm_.rank(), comm_.size())),
        coordinator_(MakeCoordinator(comm_, static_cast<double>(batch_share_) / static_cast<double>(lc_.batch_size))),
        digest_(SettingsDigest(settings, stage, options_)),
        learner_(lc_),
        start_(Start()),
        replay_(ReplayFor(lc_, comm_)),
        // a resumed run refills its buffer: the warm-up counts from where it resumed
        limiter_(lc_.updates_per_env_step, lc_.learning_starts, start_.env_steps, learner_.updates(),
                 lc_.deterministic),
        published_(learner_.online()),
        frozen_(LoadFrozen(settings, stage, options_)),  // only the actor uses them after this
        progress_log_(stage, settings.schedule.log_every_steps, start_.env_steps, learner_.updates()),
        episodes_(start_.episodes),
        sample_rng_(SampleSeed()) {}

  StageResult Run() {
    // a fresh stage's first checkpoint comes before its metrics, so that a
    // started stage always has a checkpoint to resume from
    if (!start_.resumed && coordinator_->root()) WriteCheckpointFiles(0, 0.0);
    if (coordinator_->root()) {
      metrics_.emplace(options_.out / "metrics.csv", start_.resumed && fs::exists(options_.out / "metrics.csv"));
      snapshots_.emplace(options_.out, settings_.schedule.snapshot_every_steps, start_.env_steps, start_.resumed);
    }
    t0_ = Clock::now();
    bool interrupted = false;
    {
      // rank r steps environments r n .. r n + n - 1 of the job's ranks x n
      const int n = config::UsesManyEnvs(lc_.algorithm) ? static_cast<int>(lc_.environments) : 1;
      const EnvSlice slice{comm_.rank() * n, n, comm_.size() * n};
      std::thread actor(RunActor, std::cref(settings_), std::cref(stage_), slice,
                        lc_.seed + static_cast<std::uint64_t>(start_.env_steps), frozen_, start_.env_steps,
                        std::ref(limiter_), std::ref(replay_), std::ref(published_));
      const JoinActorOnExit join{limiter_, actor};
      interrupted = Learn();  // an error in the actor is rethrown here; the last checkpoint stays as it was
    }
    Record(coordinator_->Drain());
    StageResult result;
    result.env_steps = limiter_.EnvSteps();
    result.updates = learner_.updates();
    result.episodes = episodes_;
    result.wall_s = Wall();
    result.completed = !interrupted;
    std::tie(result.mean_reward_last100, result.win_rate_last100) = RecentMeans(recent_);
    result.model = options_.out / "model.pt";
    Checkpoint(result.env_steps);
    if (coordinator_->root()) Conclude(result);
    coordinator_->FilesWritten();  // the other ranks return once rank 0 wrote them (the next stage reads the model)
    return result;
  }

 private:
  // Updates as the limiter allows, the actor's episodes recorded as they come,
  // until every step is in and every update made; true: interrupted.
  bool Learn() {
    while (true) {
      RateLimiter::Progress progress = limiter_.WaitToLearn(coordinator_->LimiterInterrupt(options_.interrupt));
      if (progress.actor_error) std::rethrow_exception(progress.actor_error);
      const std::int64_t steps = progress.env_steps;
      if (steps >= start_.env_steps + lc_.learning_starts) progress_log_.Waited(progress.waited_s);
      Record(coordinator_->Finished(progress.episodes));
      // checked on every round, so that a resumed stage's warm-up (no updates) keeps its periods
      if (coordinator_->root() && snapshots_->Due(steps) && steps < stage_.env_steps)
        Snapshot(steps, Wall());  // the last: the model
      if (progress.interrupted) return true;
      if (limiter_.AllowedUpdates(steps) > learner_.updates() && coordinator_->ReadyToUpdate(replay_)) {
        if (!Update(steps)) return true;
      } else if (limiter_.Finished(learner_.updates())) {
        return false;
      }
      if (coordinator_->root()) progress_log_.Maybe(steps, learner_.updates(), episodes_, recent_, last_loss_);
    }
  }

  // One update at `steps` env steps; false: the job stops first (an interrupt on some rank).
  bool Update(std::int64_t steps) {
    const UpdateRound round =
        coordinator_->BeforeUpdate(options_.interrupt != nullptr && options_.interrupt->load(), replay_);
    Record(round.episodes);
    if (round.stop) return false;
    const double progress = std::min(1.0, static_cast<double>(steps) / static_cast<double>(stage_.env_steps));
    const double beta = lc_.per_beta_start + progress * (1.0 - lc_.per_beta_start);
    replay_.Sample(static_cast<std::size_t>(batch_share_), beta, sample_rng_, batch_,
                   round.shards ? &*round.shards : nullptr);
    last_loss_ = learner_.Update(batch_, td_).loss;
    replay_.UpdatePriorities(batch_, td_);
    const std::int64_t updates = learner_.updates();
    if (updates % lc_.target_sync_updates == 0) learner_.SyncTarget();
    if (updates % lc_.publish_every_updates == 0) published_.Publish(learner_.online());
    if (updates % settings_.schedule.checkpoint_every_updates == 0) Checkpoint(steps);
    limiter_.Updated(updates);
    return true;
  }

  // Finished episodes into metrics.csv, the progress line and the recent means (rank 0).
  void Record(const std::vector<EpisodeRecord>& records) {
    if (records.empty() || !coordinator_->root()) return;
    for (const EpisodeRecord& r : records) {
      ++episodes_;
      progress_log_.Shielded(r);
      metrics_->Write(r, episodes_, last_loss_, Wall());
      recent_.emplace_back(r.reward, r.outcome == sim::Outcome::kWin);
      if (recent_.size() > 100) recent_.pop_front();
    }
  }

  // A checkpoint at `steps`, every episode it counts on disk before it; the ranks check they are in step.
  void Checkpoint(std::int64_t steps) {
    coordinator_->CheckInStep([&] { return WeightsChecksum(learner_.online()); }, learner_.updates());
    if (!coordinator_->root()) return;
    metrics_->Flush();
    WriteCheckpointFiles(steps, Wall());
  }

  void WriteCheckpointFiles(std::int64_t steps, double wall_s) {
    const nlohmann::json state = {{"stage", stage_.name},
                                  {"algorithm", config::AlgorithmName(lc_.algorithm)},
                                  {"hidden", config::FormatHidden(lc_.hidden)},
                                  {"settings_digest", digest_},
                                  {"env_steps", steps},
                                  {"updates", learner_.updates()},
                                  {"episodes", episodes_},
                                  {"wall_s", wall_s}};
    WriteCheckpoint(
        options_.out, [&](const fs::path& dir) { learner_.SaveCheckpoint(dir); }, state.dump(2) + "\n",
        config::ToToml(settings_));
  }

  // A snapshot carries its provenance as a stage's model does (a recipe may ship one).
  void Snapshot(std::int64_t steps, double wall_s) {
    StageResult so_far;
    so_far.env_steps = steps;
    so_far.updates = learner_.updates();
    so_far.episodes = episodes_;
    so_far.wall_s = wall_s;
    const std::string provenance = StageProvenanceJson(settings_, stage_, options_, so_far, comm_.size());
    snapshots_->Take(steps, learner_.updates(), wall_s, [&](const fs::path& file) {
      SaveModel(learner_.online(), RoleName(stage_.role), file, provenance);
    });
  }

  // Rank 0's end of the stage: the files of a finished one, or where an interrupted one continues.
  void Conclude(const StageResult& result) {
    if (!result.completed) {
      spdlog::info("{}: interrupted at {} env steps; checkpoint saved to {} (continue with --resume)", stage_.name,
                   result.env_steps, (options_.out / "checkpoint").string());
      return;
    }
    WriteStageFiles(settings_, stage_, options_, result, learner_.online(), comm_.size());
    if (settings_.schedule.snapshot_every_steps > 0 && snapshots_->last() < result.env_steps)
      Snapshot(result.env_steps, result.wall_s);
    spdlog::info("{}: done, {} env steps, {} updates, {} episodes in {:.0f} s; model {}", stage_.name, result.env_steps,
                 result.updates, result.episodes, result.wall_s, result.model.string());
  }

  // the gradients' all-reduce over the ranks, then where the stage starts
  ResumePoint Start() {
    learner_.set_communicator(comm_);
    return StartLearner(comm_, settings_, stage_, options_, digest_, learner_);
  }
  std::uint64_t SampleSeed() const {
    const std::uint64_t seed = sim::DeriveSeed(lc_.seed + static_cast<std::uint64_t>(start_.env_steps), 98);
    return comm_.rank() == 0 ? seed : sim::DeriveSeed(seed, comm_.rank());
  }
  double Wall() const { return start_.wall_s + std::chrono::duration<double>(Clock::now() - t0_).count(); }

  const config::Settings& settings_;
  const config::LearnerConfig& lc_;
  const StageSpec& stage_;
  const StageOptions options_;
  dist::Communicator& comm_;
  const std::int64_t batch_share_;
  const std::unique_ptr<StageCoordinator> coordinator_;
  const std::string digest_;
  Learner learner_;
  const ResumePoint start_;
  ReplayBuffer replay_;
  RateLimiter limiter_;
  PublishedWeights published_;
  const FrozenNetworks frozen_;
  std::optional<MetricsWriter> metrics_;  // rank 0
  std::optional<SnapshotLog> snapshots_;  // rank 0
  ProgressLog progress_log_;
  Clock::time_point t0_ = Clock::now();
  std::int64_t episodes_;
  double last_loss_ = 0.0;
  std::deque<std::pair<double, bool>> recent_;  // (reward, won) of the last 100 episodes
  Batch batch_;
  std::vector<float> td_;
  sim::Rng sample_rng_;
};

}  // namespace

StageResult TrainStage(const config::Settings& settings, const StageSpec& stage, const StageOptions& options) {
  return StageTrainer(settings, stage, options).Run();
}

}  // namespace wingman::rl
