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
#include "rl/provenance.h"
#include "rl/rate_limiter.h"
#include "rl/replay.h"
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
      if (role == Role::kBait && s.multi_no_roles) continue;  // no bait to train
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
  if (sc.multi_single_learner && sc.multi_reallocate_roles) {
    throw std::invalid_argument(
        "schedule.multi_single_learner and schedule.multi_reallocate_roles: expected at most one (a re-allocated role "
        "would take the single learner out of its role)");
  }
  if (sc.multi_no_roles && sc.multi_reallocate_roles) {
    throw std::invalid_argument(
        "schedule.multi_no_roles and schedule.multi_reallocate_roles: expected at most one (with no roles there is "
        "none to re-allocate)");
  }
  if (sc.multi_no_roles && !stage.scenarios.empty() && stage.role == Role::kBait) {
    throw std::invalid_argument(fmt::format(
        "{}: schedule.multi_no_roles leaves no bait to train; expected a pursuit turn (multi-pursuit)", stage.name));
  }
  const config::TeacherConfig& teacher = sc.teacher;
  const bool teaches =
      teacher.lesson || teacher.anneal_fraction > 0.0 || teacher.shadow || settings.learner.margin_loss_weight > 0.0;
  if (teaches && !sc.shield) {
    throw std::invalid_argument(
        "teacher.lesson, teacher.anneal_fraction, teacher.shadow and learner.margin_loss_weight: expected "
        "schedule.shield = true (they teach from the training shield's refusals)");
  }
  if (teacher.shadow && (teacher.anneal_fraction == 0.0 || settings.learner.margin_loss_weight == 0.0)) {
    throw std::invalid_argument(
        "teacher.shadow: expected teacher.anneal_fraction > 0 (a learner flying alone to watch) and "
        "learner.margin_loss_weight > 0 (the loss its labels feed)");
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
  if (!settings.schedule.multi_no_roles) {  // with no roles TrainStage names no partner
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
  provenance.platform = CurrentPlatform(static_cast<int>(settings.learner.threads)).Describe();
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

StageResult TrainStage(const config::Settings& settings, const StageSpec& stage, const StageOptions& requested) {
  // with no roles no red flies the other role: a partner named anyway is neither loaded nor recorded
  StageOptions options = requested;
  if (settings.schedule.multi_no_roles) options.partner_model.clear();
  const config::LearnerConfig& lc = settings.learner;
  const config::ScheduleConfig& sc = settings.schedule;
  const config::Algorithm algorithm = lc.algorithm;
  const int n_envs = config::UsesManyEnvs(algorithm) ? static_cast<int>(lc.environments) : 1;
  dist::Communicator& comm = options.comm != nullptr ? *options.comm : dist::Local();
  const int ranks = comm.size();
  const bool parallel = ranks > 1;
  if (lc.batch_size < ranks)
    throw std::invalid_argument(
        fmt::format("learner.batch_size {} does not split over {} ranks (expected at least one "
                    "sample per rank)",
                    lc.batch_size, ranks));
  const std::int64_t batch_share = dist::ShareOf(lc.batch_size, comm.rank(), ranks);
  CheckLevers(settings, stage);
  if (comm.root()) io::EnsureDirectory(options.out);
  at::init_num_threads();
  torch::set_num_threads(static_cast<int>(lc.threads));

  Learner learner(lc);
  learner.set_communicator(comm);
  const std::string digest = SettingsDigest(settings, stage, options);
  const ResumePoint start = StartLearner(comm, settings, stage, options, digest, learner);
  const std::int64_t start_steps = start.env_steps, start_episodes = start.episodes;
  const double start_wall_s = start.wall_s;
  const fs::path checkpoint = options.out / "checkpoint";

  ReplayConfig rc;
  // a rank's share of the capacity: the job's replay holds the last buffer_capacity
  // transitions, as one process's does
  rc.capacity =
      static_cast<std::size_t>(std::max<std::int64_t>(1, dist::ShareOf(lc.buffer_capacity, comm.rank(), ranks)));
  rc.prioritized = config::UsesPer(algorithm);
  rc.alpha = lc.per_alpha;
  rc.epsilon = lc.per_epsilon;
  rc.observation_size = sim::ObservationSize(lc.observation);
  ReplayBuffer replay(rc);
  // a resumed run refills its buffer: the warm-up counts from where it resumed
  RateLimiter limiter(lc.updates_per_env_step, lc.learning_starts, start_steps, learner.updates(), lc.deterministic);
  PublishedWeights published(learner.online());

  // the frozen networks of multi-UAV stages; only the actor uses them after this
  const FrozenNetworks frozen = LoadFrozen(settings, stage, options);

  // ---- the learner, on this thread ----
  // a fresh stage's first checkpoint comes before its metrics, so that a started
  // stage always has a checkpoint to resume from
  auto state_json = [&](std::int64_t steps, std::int64_t episodes_done, double wall_s) {
    return nlohmann::json{{"stage", stage.name},
                          {"algorithm", config::AlgorithmName(lc.algorithm)},
                          {"hidden", config::FormatHidden(lc.hidden)},
                          {"settings_digest", digest},
                          {"env_steps", steps},
                          {"updates", learner.updates()},
                          {"episodes", episodes_done},
                          {"wall_s", wall_s}};
  };
  auto write_checkpoint = [&](const nlohmann::json& state) {
    WriteCheckpoint(
        options.out, [&](const fs::path& dir) { learner.SaveCheckpoint(dir); }, state.dump(2) + "\n",
        config::ToToml(settings));
  };
  if (!start.resumed && comm.root()) write_checkpoint(state_json(0, 0, 0.0));
  std::optional<MetricsWriter> metrics;
  std::optional<SnapshotLog> snapshots;
  if (comm.root()) {
    metrics.emplace(options.out / "metrics.csv", start.resumed && fs::exists(options.out / "metrics.csv"));
    snapshots.emplace(options.out, sc.snapshot_every_steps, start_steps, start.resumed);
  }

  const auto t0 = Clock::now();
  auto wall = [&] { return start_wall_s + std::chrono::duration<double>(Clock::now() - t0).count(); };
  std::int64_t episodes = start_episodes;
  // a snapshot carries its provenance as a stage's model does (a recipe may ship one)
  auto snapshot = [&](std::int64_t steps, double wall_s) {
    StageResult so_far;
    so_far.env_steps = steps;
    so_far.updates = learner.updates();
    so_far.episodes = episodes;
    so_far.wall_s = wall_s;
    const std::string provenance = StageProvenanceJson(settings, stage, options, so_far, ranks);
    snapshots->Take(steps, learner.updates(), wall_s,
                    [&](const fs::path& file) { SaveModel(learner.online(), RoleName(stage.role), file, provenance); });
  };
  // rank r steps environments r n .. r n + n - 1 of the job's ranks x n
  const EnvSlice slice{comm.rank() * n_envs, n_envs, ranks * n_envs};
  std::thread actor_thread(RunActor, std::cref(settings), std::cref(stage), slice,
                           lc.seed + static_cast<std::uint64_t>(start_steps), frozen, start_steps, std::ref(limiter),
                           std::ref(replay), std::ref(published));
  // whatever ends this thread (an error included) stops the actor and joins it first
  struct StopActor {
    RateLimiter& limiter;
    std::thread& thread;
    ~StopActor() {
      limiter.Stop();
      if (thread.joinable()) thread.join();
    }
  } stop_actor{limiter, actor_thread};
  Batch batch;
  std::vector<float> td;
  const std::uint64_t sample_seed = sim::DeriveSeed(lc.seed + static_cast<std::uint64_t>(start_steps), 98);
  sim::Rng sample_rng(comm.rank() == 0 ? sample_seed : sim::DeriveSeed(sample_seed, comm.rank()));
  const double batch_fraction = static_cast<double>(batch_share) / static_cast<double>(lc.batch_size);
  std::vector<EpisodeRecord> pending;  // a data-parallel rank's episodes, until the next round
  double last_loss = 0.0;
  std::deque<std::pair<double, bool>> recent;  // (reward, won) of the last 100 episodes
  ProgressLog progress_log(stage, sc.log_every_steps, start_steps, learner.updates());
  bool interrupted = false;

  auto record_episodes = [&](const auto& records) {
    for (const EpisodeRecord& r : records) {
      ++episodes;
      progress_log.Shielded(r);
      metrics->Write(r, episodes, last_loss, wall());
      recent.emplace_back(r.reward, r.outcome == sim::Outcome::kWin);
      if (recent.size() > 100) recent.pop_front();
    }
  };
  // one process writes its episodes as they come; data-parallel ranks hand theirs
  // to rank 0 at the next update round
  auto take_episodes = [&](std::deque<EpisodeRecord>& records) {
    if (parallel)
      pending.insert(pending.end(), records.begin(), records.end());
    else
      record_episodes(records);
    records.clear();
  };
  auto checkpoint_now = [&](std::int64_t steps) {
    if (parallel) CheckInStep(comm, WeightsChecksum(learner.online()), learner.updates());
    if (!comm.root()) return;
    metrics->Flush();  // every episode the checkpoint counts is on disk before it
    write_checkpoint(state_json(steps, episodes, wall()));
  };

  std::exception_ptr actor_error;
  while (true) {
    // data-parallel ranks learn of an interrupt together, at an update round
    RateLimiter::Progress progress = limiter.WaitToLearn(parallel ? nullptr : options.interrupt);
    if (progress.actor_error) {
      actor_error = progress.actor_error;
      break;
    }
    const std::int64_t steps = progress.env_steps;
    if (steps >= start_steps + lc.learning_starts) progress_log.Waited(progress.waited_s);
    take_episodes(progress.episodes);
    // checked on every round, so that a resumed stage's warm-up (no updates) keeps its periods
    if (comm.root() && snapshots->Due(steps) && steps < stage.env_steps)
      snapshot(steps, wall());  // the last: the model
    if (progress.interrupted) {
      interrupted = true;
      break;
    }
    // (a data-parallel rank's replay has its steps' transitions once it may update)
    const bool may_update = limiter.AllowedUpdates(steps) > learner.updates() && (parallel || replay.size() > 0);
    if (may_update) {
      UpdateRound round;
      if (parallel) {
        round = AgreeOnUpdate(comm, options.interrupt != nullptr && options.interrupt->load(), replay, batch_fraction,
                              pending);
        if (comm.root()) record_episodes(round.episodes);
        if (round.stop) {
          interrupted = true;
          break;
        }
      }
      const double progress = std::min(1.0, static_cast<double>(steps) / static_cast<double>(stage.env_steps));
      const double beta = lc.per_beta_start + progress * (1.0 - lc.per_beta_start);
      replay.Sample(static_cast<std::size_t>(batch_share), beta, sample_rng, batch, parallel ? &round.shards : nullptr);
      last_loss = learner.Update(batch, td).loss;
      replay.UpdatePriorities(batch, td);
      if (learner.updates() % lc.target_sync_updates == 0) learner.SyncTarget();
      if (learner.updates() % lc.publish_every_updates == 0) published.Publish(learner.online());
      if (learner.updates() % sc.checkpoint_every_updates == 0) checkpoint_now(steps);
      limiter.Updated(learner.updates());
    } else if (limiter.Finished(learner.updates())) {
      break;
    }
    if (comm.root()) progress_log.Maybe(steps, learner.updates(), episodes, recent, last_loss);
  }
  limiter.Stop();
  actor_thread.join();
  if (actor_error) std::rethrow_exception(actor_error);  // the last checkpoint stays as it was
  if (parallel) {
    std::vector<EpisodeRecord> last = GatherEpisodes(comm, pending);
    if (comm.root()) record_episodes(last);
  }

  StageResult result;
  result.env_steps = limiter.EnvSteps();
  result.updates = learner.updates();
  result.episodes = episodes;
  result.wall_s = wall();
  result.completed = !interrupted;
  std::tie(result.mean_reward_last100, result.win_rate_last100) = RecentMeans(recent);
  checkpoint_now(result.env_steps);
  // the other ranks return once rank 0 wrote the files (the next stage reads the model)
  struct AfterRoot {
    dist::Communicator& comm;
    bool parallel;
    ~AfterRoot() {
      if (parallel && std::uncaught_exceptions() == 0) comm.Barrier();
    }
  } after_root{comm, parallel};
  result.model = options.out / "model.pt";
  if (!comm.root()) return result;
  if (interrupted) {
    spdlog::info("{}: interrupted at {} env steps; checkpoint saved to {} (continue with --resume)", stage.name,
                 result.env_steps, checkpoint.string());
    return result;
  }
  WriteStageFiles(settings, stage, options, result, learner.online(), ranks);
  if (sc.snapshot_every_steps > 0 && snapshots->last() < result.env_steps) snapshot(result.env_steps, result.wall_s);
  spdlog::info("{}: done, {} env steps, {} updates, {} episodes in {:.0f} s; model {}", stage.name, result.env_steps,
               result.updates, result.episodes, result.wall_s, result.model.string());
  return result;
}

}  // namespace wingman::rl
