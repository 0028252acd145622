#include "rl/trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <exception>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <ATen/Parallel.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include "io/atomic_file.h"
#include "io/plot.h"
#include "rl/learner.h"
#include "rl/replay.h"
#include "rl/stage_files.h"
#include "rl/team_env.h"
#include "sim/actions.h"
#include "team/allocation.h"

namespace wingman::rl {

namespace fs = std::filesystem;

std::vector<StageSpec> OneVsOneSchedule(const ScheduleConfig& s) {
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

StageSpec MultiTurn(const ScheduleConfig& s, Role role, const std::string& name) {
  StageSpec turn{name, role, Opponent::kMatrix, s.multi_steps, {}};
  for (const sim::Scenario& c : sim::ParseScenarioList(s.multi_scenarios))
    if (role == Role::kPursuit || team::BaitCount(c.red_count, c.blue_count) > 0) turn.scenarios.push_back(c);
  if (turn.scenarios.empty())
    throw std::invalid_argument("schedule.multi_scenarios '" + s.multi_scenarios +
                                "' has no scenario with a bait (expected one with 2 or more UAVs a side)");
  return turn;
}

}  // namespace

std::vector<StageSpec> MultiSchedule(const ScheduleConfig& s) {
  std::vector<StageSpec> turns;
  for (std::int64_t round = 1; round <= s.multi_rounds; ++round)
    for (Role role : {Role::kPursuit, Role::kBait})
      turns.push_back(MultiTurn(s, role, fmt::format("multi-{}-{}", RoleName(role), round)));
  return turns;
}

StageSpec FindStage(const std::string& name, const ScheduleConfig& schedule) {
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

double EnvironmentEpsilon(const LearnerConfig& c, int i, int n) {
  if (n <= 1) return c.epsilon_base;
  return std::pow(c.epsilon_base, 1.0 + c.epsilon_exponent * i / (n - 1.0));
}

namespace {

using Clock = std::chrono::steady_clock;

struct EpisodeRecord {
  std::int64_t step = 0;  // env steps when it ended
  int env = 0;
  double reward = 0.0;
  sim::Outcome outcome = sim::Outcome::kOngoing;
  double epsilon = 0.0;
};

/// What the actor and the learner share.
struct Shared {
  std::mutex mutex;
  std::condition_variable changed;
  std::int64_t env_steps = 0;
  std::int64_t updates = 0;
  bool actor_done = false;
  bool stop = false;
  std::exception_ptr actor_error;  // what ended the actor early, for the learner's thread to rethrow
  std::deque<EpisodeRecord> episodes;  // finished, not yet written
  std::mutex weights_mutex;
  std::int64_t weights_version = 0;
};

/// Updates the learner may have made after `env_steps` steps.
std::int64_t AllowedUpdates(const LearnerConfig& c, std::int64_t env_steps) {
  if (env_steps < c.learning_starts) return 0;
  return static_cast<std::int64_t>(std::floor(static_cast<double>(env_steps - c.learning_starts) * c.updates_per_env_step));
}

// Fault injection for the kill-and-resume test (tests/scripts/kill_resume.sh):
// WINGMAN_FAULT_CHECKPOINT_DELAY_MS widens each step of a checkpoint write so
// that random kills land inside it. Unset in normal runs.
void FaultDelay() {
  static const int ms = [] {
    const char* v = std::getenv("WINGMAN_FAULT_CHECKPOINT_DELAY_MS");
    return v == nullptr ? 0 : std::max(0, std::atoi(v));
  }();
  if (ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(ms));
}

void WriteCheckpoint(const fs::path& out, const Learner& learner, const config::Settings& settings,
                     const nlohmann::json& state) {
  // a complete new directory is built beside the old one, then swapped in; a
  // kill between the renames leaves checkpoint.old whole (RecoverCheckpoint)
  const fs::path tmp = out / "checkpoint.tmp";
  const fs::path dir = out / "checkpoint";
  const fs::path old = out / "checkpoint.old";
  fs::remove_all(tmp);
  learner.SaveCheckpoint(tmp);
  FaultDelay();
  io::WriteFileAtomically(tmp / "state.json", state.dump(2) + "\n");
  io::WriteFileAtomically(tmp / "config.toml", config::ToToml(settings));
  RecoverCheckpoint(out);  // a swap a kill left half done is finished first
  fs::remove_all(old);
  if (fs::exists(dir)) fs::rename(dir, old);
  FaultDelay();
  fs::rename(tmp, dir);
  FaultDelay();
  fs::remove_all(old);
}

/// Where a stage continues from: nothing (a fresh start) or its checkpoint.
struct ResumePoint {
  bool resumed = false;
  std::int64_t env_steps = 0, episodes = 0;
  double wall_s = 0.0;
};

/// What a checkpoint must have been written under to be resumed: every setting,
/// the stage, and the frozen partner of a multi-UAV turn.
std::string SettingsDigest(const config::Settings& settings, const StageSpec& stage, const StageOptions& options) {
  return Digest(config::ToToml(settings) + "\nstage = " + stage.name + "\npartner = " + options.partner_model.string() + "\n");
}

/// Loads the learner from out/checkpoint when it is of this stage and these
/// settings, and cuts metrics.csv back to it; a stage never started starts.
ResumePoint Resume(const fs::path& out, const StageSpec& stage, const std::string& digest,
                   const std::string& expected_hidden, Learner& learner) {
  const fs::path checkpoint = RecoverCheckpoint(out);
  const fs::path state_file = checkpoint / "state.json", metrics = out / "metrics.csv";
  if (!fs::exists(state_file)) {
    if (fs::exists(metrics)) {
      throw ModelError(fmt::format("{}: the stage has metrics but no checkpoint to resume from (expected {}; "
                                   "start over without --resume)", out.string(), state_file.string()));
    }
    spdlog::info("{}: nothing to resume in {}: starting the stage", stage.name, out.string());
    return {};
  }
  ResumePoint p;
  std::string stage_name, hidden, written_digest;
  std::int64_t updates = 0;
  try {
    std::ifstream in(state_file);
    const nlohmann::json state = nlohmann::json::parse(in);
    stage_name = state.at("stage").get<std::string>();
    hidden = state.at("hidden").get<std::string>();
    written_digest = state.value("settings_digest", std::string());
    updates = state.at("updates").get<std::int64_t>();
    p.env_steps = state.at("env_steps").get<std::int64_t>();
    p.episodes = state.at("episodes").get<std::int64_t>();
    p.wall_s = state.at("wall_s").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw ModelError(fmt::format("{}: not a Wingman checkpoint state ({})", state_file.string(), e.what()));
  }
  if (stage_name != stage.name)
    throw ModelError(fmt::format("{}: the checkpoint is of stage '{}', not '{}'", checkpoint.string(), stage_name, stage.name));
  if (hidden != expected_hidden)
    throw ModelError(fmt::format("{}: the checkpoint has hidden layers {} but the config expects {} (learner.hidden)",
                                 checkpoint.string(), hidden, expected_hidden));
  if (written_digest.empty()) {
    spdlog::warn("{}: the checkpoint predates settings digests: its settings cannot be checked", checkpoint.string());
  } else if (written_digest != digest) {
    throw ModelError(fmt::format("{}: the checkpoint was written under other settings (digest {}, now {}): resume with "
                                 "the same --config, --set, --pursuit and --bait, or start over without --resume",
                                 checkpoint.string(), written_digest, digest));
  }
  if (p.env_steps < 0 || p.episodes < 0 || updates < 0 || !std::isfinite(p.wall_s) || p.env_steps > stage.env_steps)
    throw ModelError(fmt::format("{}: the checkpoint's counters are out of range for stage {}", state_file.string(), stage.name));
  learner.LoadCheckpoint(checkpoint);
  learner.set_updates(updates);
  if (fs::exists(metrics)) TruncateMetrics(metrics, p.episodes);
  else if (p.episodes > 0)
    throw ModelError(fmt::format("{}: missing, but the checkpoint counts {} episodes", metrics.string(), p.episodes));
  p.resumed = true;
  spdlog::info("{}: resuming at {} env steps, {} updates", stage.name, p.env_steps, updates);
  return p;
}

}  // namespace

std::vector<EpisodePoint> ReadMetrics(const fs::path& csv) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error(csv.string() + ": cannot read the metrics");
  std::string line;
  std::getline(in, line);  // header
  std::vector<EpisodePoint> points;
  while (std::getline(in, line)) {
    // step,episode,env,episode_reward,outcome,epsilon,loss,wall_s
    std::vector<std::string> f;
    std::size_t start = 0;
    for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1)
      f.push_back(line.substr(start, comma - start));
    f.push_back(line.substr(start));
    if (f.size() < 8) continue;
    points.push_back({std::stod(f[0]), std::stod(f[3]), std::stod(f[7]), f[4] == "win", std::stod(f[5])});
  }
  return points;
}

std::vector<std::pair<double, double>> MovingAverage(const std::vector<EpisodePoint>& points, bool by_wall, int window) {
  std::vector<std::pair<double, double>> curve;
  double sum = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    sum += points[i].reward;
    if (i >= static_cast<std::size_t>(window)) sum -= points[i - window].reward;
    const double n = static_cast<double>(std::min<std::size_t>(i + 1, window));
    curve.emplace_back(by_wall ? points[i].wall_s : points[i].step, sum / n);
  }
  return curve;
}

void PlotRewardCurve(const fs::path& metrics_csv, const fs::path& png, const std::string& title) {
  const std::vector<EpisodePoint> points = ReadMetrics(metrics_csv);
  std::vector<std::pair<double, double>> raw;
  for (const EpisodePoint& p : points) raw.emplace_back(p.step, p.reward);
  io::PlotSeries(png, title + ": episode reward", "environment steps", "episode reward",
                 {"episode", "mean of 50 episodes"}, {raw, MovingAverage(points, false, 50)});
}

StageResult TrainStage(const config::Settings& settings, const StageSpec& stage, const StageOptions& options) {
  const LearnerConfig& lc = settings.learner;
  const ScheduleConfig& sc = settings.schedule;
  const Algorithm algorithm = ParseAlgorithm(lc.algorithm);
  const int n_envs = UsesManyEnvs(algorithm) ? static_cast<int>(lc.environments) : 1;
  io::EnsureDirectory(options.out);
  at::init_num_threads();
  torch::set_num_threads(static_cast<int>(lc.threads));

  Learner learner(lc);
  const std::string digest = SettingsDigest(settings, stage, options);
  const ResumePoint start = options.resume ? Resume(options.out, stage, digest, lc.hidden, learner) : ResumePoint{};
  const std::int64_t start_steps = start.env_steps, start_episodes = start.episodes;
  const double start_wall_s = start.wall_s;
  const fs::path checkpoint = options.out / "checkpoint";
  if (!start.resumed && !options.init_model.empty()) {
    learner.InitFromModel(options.init_model);
    spdlog::info("{}: starting from {}", stage.name, options.init_model.string());
  }

  ReplayConfig rc;
  rc.capacity = static_cast<std::size_t>(lc.buffer_capacity);
  rc.prioritized = UsesPer(algorithm);
  rc.alpha = lc.per_alpha;
  rc.epsilon = lc.per_epsilon;
  ReplayBuffer replay(rc);

  Shared shared;
  shared.env_steps = start_steps;
  shared.updates = learner.updates();
  // the steps this run must still make before its first update: a resumed run refills its buffer
  const std::int64_t warmup_base = start_steps;
  const std::int64_t base_updates = learner.updates();
  auto allowed_updates = [&](std::int64_t steps) { return base_updates + AllowedUpdates(lc, steps - warmup_base); };

  QNetwork published(sim::kObservationSize, ParseHidden(lc.hidden), sim::kActionCount);
  CopyParameters(learner.online(), published);

  // the other role's frozen policy, for multi-UAV stages; only the actor uses it after this
  const bool multi = !stage.scenarios.empty();
  QNetwork partner{nullptr};
  if (multi) {
    if (options.partner_model.empty())
      throw ModelError(fmt::format("{}: a multi-UAV stage needs the {} model the other role flies", stage.name,
                                   stage.role == Role::kPursuit ? "bait" : "pursuit"));
    ModelInfo info;
    partner = LoadModel(options.partner_model, &info);
    const std::string expected = stage.role == Role::kPursuit ? "bait" : "pursuit";
    if (info.role != expected)
      throw ModelError(fmt::format("{}: holds a {} policy, expected a {} one for {}", options.partner_model.string(),
                                   info.role, expected, stage.name));
  }

  // ---- the actor: every environment, one batched forward pass per network per step ----
  auto actor = [&] {
   try {
    at::init_num_threads();
    torch::set_num_threads(1);
    torch::NoGradGuard no_grad;
    QNetwork net(sim::kObservationSize, ParseHidden(lc.hidden), sim::kActionCount);
    std::int64_t version = -1;
    std::vector<std::unique_ptr<TrainingEnv>> envs;
    std::vector<double> eps(n_envs);
    for (int i = 0; i < n_envs; ++i) {
      const std::uint64_t env_seed = sim::DeriveSeed(lc.seed + static_cast<std::uint64_t>(start_steps), 100 + i);
      if (multi)
        envs.push_back(std::make_unique<TeamEnv>(settings.model, stage.role, stage.scenarios, sc.episode_time_limit_s,
                                                 env_seed, sc.multi_reallocate_roles));
      else
        envs.push_back(std::make_unique<DuelEnv>(settings.model, stage.role, stage.opponent, sc.episode_time_limit_s,
                                                 env_seed, sc.matrix_scripted_share));
      eps[i] = EnvironmentEpsilon(lc, i, n_envs);
    }
    sim::Rng rng(sim::DeriveSeed(lc.seed + static_cast<std::uint64_t>(start_steps), 99));
    std::vector<float> learner_obs, partner_obs;
    std::vector<std::size_t> learner_end(n_envs), partner_end(n_envs);  // per env, in rows
    std::vector<int> learner_actions, partner_actions;
    std::vector<Transition> transitions;
    std::vector<EpisodeRecord> finished;
    // greedy actions of `network` for the rows of `obs`
    auto greedy = [](QNetwork& network, std::vector<float>& obs, std::vector<int>& actions) {
      const std::int64_t rows = static_cast<std::int64_t>(obs.size()) / sim::kObservationSize;
      actions.assign(rows, 0);
      if (rows == 0) return;
      const torch::Tensor best =
          network->forward(torch::from_blob(obs.data(), {rows, sim::kObservationSize})).argmax(1).contiguous();
      const std::int64_t* a = best.data_ptr<std::int64_t>();
      for (std::int64_t k = 0; k < rows; ++k) actions[k] = static_cast<int>(a[k]);
    };
    std::int64_t steps = start_steps;
    while (steps < stage.env_steps) {
      {
        std::unique_lock lock(shared.mutex);
        // the ratio is enforced: the actor may run at most one update's worth of steps ahead
        shared.changed.wait(lock, [&] {
          return shared.stop || allowed_updates(shared.env_steps) <= shared.updates + 1;
        });
        if (shared.stop) break;
      }
      {
        const std::lock_guard wl(shared.weights_mutex);
        if (shared.weights_version != version) {
          CopyParameters(published, net);
          version = shared.weights_version;
        }
      }
      learner_obs.clear();
      partner_obs.clear();
      for (int i = 0; i < n_envs; ++i) {
        envs[i]->Observe(learner_obs, partner_obs);
        learner_end[i] = learner_obs.size() / sim::kObservationSize;
        partner_end[i] = partner_obs.size() / sim::kObservationSize;
      }
      greedy(net, learner_obs, learner_actions);
      if (multi) greedy(partner, partner_obs, partner_actions);
      double e = 0.0;
      if (n_envs == 1) {  // single-environment algorithms: linear decay
        const double frac = std::min(1.0, static_cast<double>(steps) /
                                              (lc.single_env_epsilon_decay_fraction * static_cast<double>(stage.env_steps)));
        e = lc.single_env_epsilon_start + frac * (lc.single_env_epsilon_end - lc.single_env_epsilon_start);
      }
      finished.clear();
      transitions.clear();
      std::size_t l0 = 0, p0 = 0;
      for (int i = 0; i < n_envs; ++i) {
        if (n_envs > 1) e = eps[i];
        for (std::size_t k = l0; k < learner_end[i]; ++k)
          if (rng.Uniform01() < e) learner_actions[k] = static_cast<int>(rng.UniformInt(sim::kActionCount));
        const EpisodeStep r = envs[i]->Step(std::span<const int>(learner_actions).subspan(l0, learner_end[i] - l0),
                                            std::span<const int>(partner_actions).subspan(p0, partner_end[i] - p0),
                                            transitions);
        l0 = learner_end[i];
        p0 = partner_end[i];
        if (r.done) finished.push_back({steps + i + 1, i, r.episode_reward, r.outcome, e});
      }
      replay.Add(transitions);
      steps += n_envs;
      {
        const std::lock_guard lock(shared.mutex);
        shared.env_steps = steps;
        for (const EpisodeRecord& rec : finished) shared.episodes.push_back(rec);
      }
      shared.changed.notify_all();
    }
   } catch (...) {  // handed to the learner's thread, which stops and rethrows it
    const std::lock_guard lock(shared.mutex);
    shared.actor_error = std::current_exception();
   }
    {
      const std::lock_guard lock(shared.mutex);
      shared.actor_done = true;
    }
    shared.changed.notify_all();
  };

  // ---- the learner, on this thread ----
  // a fresh stage's first checkpoint comes before its metrics, so that a started
  // stage always has a checkpoint to resume from
  auto state_json = [&](std::int64_t steps, std::int64_t episodes_done, double wall_s) {
    return nlohmann::json{{"stage", stage.name}, {"algorithm", lc.algorithm}, {"hidden", lc.hidden},
                          {"settings_digest", digest}, {"env_steps", steps}, {"updates", learner.updates()},
                          {"episodes", episodes_done}, {"wall_s", wall_s}};
  };
  if (!start.resumed) WriteCheckpoint(options.out, learner, settings, state_json(0, 0, 0.0));
  const bool append = start.resumed && fs::exists(options.out / "metrics.csv");
  std::ofstream metrics(options.out / "metrics.csv", append ? std::ios::app : std::ios::trunc);
  if (!metrics) throw std::runtime_error((options.out / "metrics.csv").string() + ": cannot write");
  if (!append) metrics << kMetricsHeader << "\n" << std::flush;

  const auto t0 = Clock::now();
  auto wall = [&] { return start_wall_s + std::chrono::duration<double>(Clock::now() - t0).count(); };
  std::thread actor_thread(actor);
  // whatever ends this thread (an error included) stops the actor and joins it first
  struct StopActor {
    Shared& shared;
    std::thread& thread;
    ~StopActor() {
      {
        const std::lock_guard lock(shared.mutex);
        shared.stop = true;
      }
      shared.changed.notify_all();
      if (thread.joinable()) thread.join();
    }
  } stop_actor{shared, actor_thread};
  Batch batch;
  std::vector<float> td;
  sim::Rng sample_rng(sim::DeriveSeed(lc.seed + static_cast<std::uint64_t>(start_steps), 98));
  double last_loss = 0.0;
  std::int64_t episodes = start_episodes;
  std::deque<std::pair<double, bool>> recent;  // (reward, won) of the last 100 episodes
  std::int64_t next_log = start_steps + sc.log_every_steps;
  auto last_log_time = Clock::now();
  std::int64_t last_log_steps = start_steps, last_log_updates = learner.updates();
  bool interrupted = false;

  auto drain_episodes = [&](std::deque<EpisodeRecord>& records) {
    for (const EpisodeRecord& r : records) {
      ++episodes;
      metrics << fmt::format("{},{},{},{:.4f},{},{:.5f},{:.6f},{:.2f}\n", r.step, episodes, r.env, r.reward,
                             sim::OutcomeName(r.outcome), r.epsilon, last_loss, wall());
      recent.emplace_back(r.reward, r.outcome == sim::Outcome::kWin);
      if (recent.size() > 100) recent.pop_front();
    }
    records.clear();
  };
  auto checkpoint_now = [&](std::int64_t steps) {
    metrics.flush();  // every episode the checkpoint counts is on disk before it
    if (!metrics) throw std::runtime_error((options.out / "metrics.csv").string() + ": cannot write");
    WriteCheckpoint(options.out, learner, settings, state_json(steps, episodes, wall()));
  };

  double waited_s = 0.0;  // the learner waiting for the actor, since the last progress line
  while (true) {
    std::int64_t steps;
    std::deque<EpisodeRecord> records;
    {
      std::unique_lock lock(shared.mutex);
      const auto wait_start = Clock::now();
      shared.changed.wait(lock, [&] {
        return shared.actor_done || allowed_updates(shared.env_steps) > shared.updates ||
               !shared.episodes.empty() || (options.interrupt && options.interrupt->load());
      });
      if (shared.actor_error) break;
      if (shared.env_steps >= warmup_base + lc.learning_starts)
        waited_s += std::chrono::duration<double>(Clock::now() - wait_start).count();
      steps = shared.env_steps;
      records.swap(shared.episodes);
      if (options.interrupt && options.interrupt->load()) {
        shared.stop = true;
        interrupted = true;
      }
    }
    drain_episodes(records);
    if (interrupted) break;
    const bool may_update = allowed_updates(steps) > learner.updates() && replay.size() > 0;
    if (may_update) {
      const double progress = std::min(1.0, static_cast<double>(steps) / static_cast<double>(stage.env_steps));
      const double beta = lc.per_beta_start + progress * (1.0 - lc.per_beta_start);
      replay.Sample(static_cast<std::size_t>(lc.batch_size), beta, sample_rng, batch);
      last_loss = learner.Update(batch, td).loss;
      replay.UpdatePriorities(batch, td);
      if (learner.updates() % lc.target_sync_updates == 0) learner.SyncTarget();
      if (learner.updates() % lc.publish_every_updates == 0) {
        const std::lock_guard wl(shared.weights_mutex);
        CopyParameters(learner.online(), published);
        ++shared.weights_version;
      }
      if (learner.updates() % sc.checkpoint_every_updates == 0) checkpoint_now(steps);
      {
        const std::lock_guard lock(shared.mutex);
        shared.updates = learner.updates();
      }
      shared.changed.notify_all();
    } else {
      const std::lock_guard lock(shared.mutex);
      if (shared.actor_done && shared.episodes.empty() && allowed_updates(shared.env_steps) <= learner.updates()) break;
    }
    if (steps >= next_log) {
      next_log += sc.log_every_steps;
      const double dt = std::chrono::duration<double>(Clock::now() - last_log_time).count();
      const double steps_per_s = (steps - last_log_steps) / std::max(dt, 1e-9);
      const double updates_per_s = (learner.updates() - last_log_updates) / std::max(dt, 1e-9);
      double mean = 0.0, wins = 0.0;
      for (const auto& [r, w] : recent) {
        mean += r;
        wins += w ? 1.0 : 0.0;
      }
      const double n = std::max<std::size_t>(1, recent.size());
      const double eta = (stage.env_steps - steps) / std::max(steps_per_s, 1e-9);
      spdlog::info("{}: {}/{} steps, {} episodes, mean reward {:.2f}, win rate {:.0f}% (last {}), "
                   "{:.1f} updates/s, {:.0f} env steps/s, learner waited {:.0f}%, loss {:.4f}, ETA {:.0f} s",
                   stage.name, steps, stage.env_steps, episodes, mean / n, 100.0 * wins / n, recent.size(),
                   updates_per_s, steps_per_s, 100.0 * waited_s / std::max(dt, 1e-9), last_loss, eta);
      waited_s = 0.0;
      last_log_time = Clock::now();
      last_log_steps = steps;
      last_log_updates = learner.updates();
    }
  }
  {
    const std::lock_guard lock(shared.mutex);
    shared.stop = true;
  }
  shared.changed.notify_all();
  actor_thread.join();
  if (shared.actor_error) std::rethrow_exception(shared.actor_error);  // the last checkpoint stays as it was

  StageResult result;
  result.env_steps = shared.env_steps;
  result.updates = learner.updates();
  result.episodes = episodes;
  result.wall_s = wall();
  result.completed = !interrupted;
  double mean = 0.0, wins = 0.0;
  for (const auto& [r, w] : recent) {
    mean += r;
    wins += w ? 1.0 : 0.0;
  }
  result.mean_reward_last100 = recent.empty() ? 0.0 : mean / recent.size();
  result.win_rate_last100 = recent.empty() ? 0.0 : wins / recent.size();
  checkpoint_now(result.env_steps);
  if (interrupted) {
    spdlog::info("{}: interrupted at {} env steps; checkpoint saved to {} (continue with --resume)", stage.name,
                 result.env_steps, checkpoint.string());
    return result;
  }
  PlotRewardCurve(options.out / "metrics.csv", options.out / "reward_curve.png", stage.name);
  result.model = options.out / "model.pt";
  SaveModel(learner.online(), RoleName(stage.role), result.model);
  io::WriteFileAtomically(options.out / "config.toml", config::ToToml(settings));
  nlohmann::ordered_json summary = {
      {"stage", stage.name}, {"role", RoleName(stage.role)}, {"opponent", OpponentName(stage.opponent)},
      {"algorithm", lc.algorithm}, {"hidden", lc.hidden}, {"env_steps", result.env_steps},
      {"updates", result.updates}, {"episodes", result.episodes}, {"wall_s", result.wall_s},
      {"mean_reward_last100", result.mean_reward_last100}, {"win_rate_last100", result.win_rate_last100},
      {"init_model", options.init_model.string()}, {"partner_model", options.partner_model.string()}};
  if (multi) {
    std::vector<std::string> names;
    for (const sim::Scenario& c : stage.scenarios) names.push_back(c.Name());
    summary["scenarios"] = fmt::format("{}", fmt::join(names, ","));
  }
  io::WriteFileAtomically(options.out / "summary.json", summary.dump(2) + "\n");
  spdlog::info("{}: done, {} env steps, {} updates, {} episodes in {:.0f} s; model {}", stage.name, result.env_steps,
               result.updates, result.episodes, result.wall_s, result.model.string());
  return result;
}

}  // namespace wingman::rl
