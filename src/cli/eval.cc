#include "cli/eval.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <system_error>
#include <thread>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "cli/errors.h"
#include "cli/number_options.h"
#include "cli/output_folder.h"
#include "cli/policy_spec.h"
#include "cli/simulate.h"
#include "io/atomic_file.h"
#include "io/replay_html.h"
#include "sim/engagement.h"
#include "sim/policy.h"
#include "sim/scenario.h"

namespace wingman::cli {

namespace {

struct EpisodeResult {
  EpisodeRecord record;
  double distance_sum_m = 0.0;  // over decisions and live reds
  std::int64_t distance_samples = 0;
};

// Follows an episode: after each Step, records its removals with their causes,
// judged against what each victim was flying at when the period began (its
// policy's assigned target, else its nearest live opponent).
class RemovalLog {
 public:
  RemovalLog(const sim::Engagement& e, const sim::Policy& red, const sim::Policy& blue) : red_(&red), blue_(&blue) {
    nearest_.resize(e.uav_count());
    Aim(e);
  }
  void AfterStep(const sim::Engagement& e, std::vector<Removal>& out) {
    for (const sim::Event& event : e.LastStepEvents()) {
      const sim::Uav& victim = e.uav(event.target);
      const int assigned = (victim.team == sim::Team::kRed ? red_ : blue_)->AssignedTarget(event.target);
      const int aim = assigned >= 0 ? assigned : nearest_[event.target];
      out.push_back({event.t_s, event.target, victim.team, event.by, sim::CauseOf(e, event, aim)});
    }
    Aim(e);
  }

 private:
  void Aim(const sim::Engagement& e) {
    for (int id = 0; id < e.uav_count(); ++id) nearest_[id] = e.uav(id).alive ? sim::NearestOpponent(e, id) : -1;
  }
  const sim::Policy* red_;
  const sim::Policy* blue_;
  std::vector<int> nearest_;  // by UAV id, at the start of the coming period
};

// Adds each live red's distance to its nearest live blue.
void SampleDistances(const sim::Engagement& e, EpisodeResult& r) {
  for (int red : e.TeamIds(sim::Team::kRed)) {
    if (!e.uav(red).alive) continue;
    double best = -1.0;
    for (int blue : e.TeamIds(sim::Team::kBlue)) {
      if (!e.uav(blue).alive) continue;
      const sim::Vec3 p = sim::LineOfSight(e.uav(red).state, e.uav(blue).state);
      const double d = std::sqrt(sim::Dot(p, p));
      if (best < 0.0 || d < best) best = d;
    }
    if (best >= 0.0) {
      r.distance_sum_m += best;
      ++r.distance_samples;
    }
  }
}

EpisodeResult PlayEpisode(const config::Settings& settings, const sim::Scenario& scenario, double time_limit_s,
                          std::uint64_t seed, sim::Policy& red, sim::Policy& blue) {
  sim::Engagement e(settings.model, scenario, time_limit_s, seed);
  EpisodeResult r;
  SampleDistances(e, r);
  RemovalLog removals(e, red, blue);
  sim::RunEngagement(e, red, blue, seed, [&](const sim::Engagement& now) {
    SampleDistances(now, r);
    removals.AfterStep(now, r.record.removals);
  });
  if (e.numerical_fault()) throw std::runtime_error(e.fault_message());
  if (const std::optional<sim::ShieldTally> tally = red.ShieldCount()) {
    r.record.shield_decisions = tally->decisions;
    r.record.shield_overrides = tally->overrides;
  }
  r.record.scenario = scenario.Name();
  r.record.time_limit_s = time_limit_s;
  r.record.seed = seed;
  r.record.outcome = e.outcome();
  r.record.duration_s = e.time_s();
  for (int id = 0; id < e.uav_count(); ++id) r.record.uav_names.push_back(e.UavName(id));
  return r;
}

// A rank's played episodes as bytes for rank 0, which knows each job's scenario,
// time limit and seed from its index; bit-exact, so that the tables rank 0
// computes are those of one process.
std::string PackResults(const std::vector<std::size_t>& jobs, const std::vector<EpisodeResult>& results) {
  dist::Packer p;
  for (std::size_t job : jobs) {
    const EpisodeResult& r = results[job];
    p.Put(static_cast<double>(job));
    p.Put(static_cast<double>(r.record.outcome));
    p.Put(r.record.duration_s);
    p.Put(r.distance_sum_m);
    p.Put(static_cast<double>(r.distance_samples));
    p.Put(static_cast<double>(r.record.shield_decisions));
    p.Put(static_cast<double>(r.record.shield_overrides));
    p.Put(static_cast<double>(r.record.uav_names.size()));
    for (const std::string& name : r.record.uav_names) p.Put(name);
    p.Put(static_cast<double>(r.record.removals.size()));
    for (const Removal& m : r.record.removals) {
      p.Put(m.t_s);
      p.Put(static_cast<double>(m.victim));
      p.Put(static_cast<double>(m.team));
      p.Put(static_cast<double>(m.by));
      p.Put(static_cast<double>(m.cause));
    }
  }
  return p.bytes();
}

void UnpackResults(const std::string& bytes, std::vector<EpisodeResult>& results) {
  dist::Unpacker u(bytes);
  while (!u.done()) {
    const auto job = static_cast<std::size_t>(u.Double());
    if (job >= results.size()) throw std::runtime_error("eval: a rank sent an episode that is not in the evaluation");
    EpisodeResult& r = results[job];
    r.record.outcome = static_cast<sim::Outcome>(static_cast<int>(u.Double()));
    r.record.duration_s = u.Double();
    r.distance_sum_m = u.Double();
    r.distance_samples = static_cast<std::int64_t>(u.Double());
    r.record.shield_decisions = static_cast<std::int64_t>(u.Double());
    r.record.shield_overrides = static_cast<std::int64_t>(u.Double());
    for (auto n = static_cast<std::size_t>(u.Double()); n > 0; --n) r.record.uav_names.push_back(u.String());
    for (auto n = static_cast<std::size_t>(u.Double()); n > 0; --n) {
      Removal m;
      m.t_s = u.Double();
      m.victim = static_cast<int>(u.Double());
      m.team = static_cast<sim::Team>(static_cast<int>(u.Double()));
      m.by = static_cast<int>(u.Double());
      m.cause = static_cast<sim::RemovalCause>(static_cast<int>(u.Double()));
      r.record.removals.push_back(m);
    }
  }
}

}  // namespace

void CheckEvalOptions(const EvalOptions& o) {
  if (o.scenarios.empty()) throw UsageError("--scenarios: expected at least one NvM scenario");
  std::vector<std::string> names;
  for (const std::string& s : o.scenarios) {
    try {
      names.push_back(sim::ParseScenario(s).Name());
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--scenarios: ") + e.what());
    }
    if (std::count(names.begin(), names.end(), names.back()) > 1)
      throw UsageError("--scenarios: " + names.back() + " is listed twice (expected each scenario once)");
  }
  if (o.time_limits_s.empty()) throw UsageError("--time-limits: expected at least one time limit in seconds");
  for (std::size_t k = 0; k < o.time_limits_s.size(); ++k) {
    const double t = o.time_limits_s[k];
    if (!(t > 0.0) || !(t <= sim::kMaxTimeLimitS))
      throw UsageError(
          fmt::format("--time-limits: {} is not a positive number of seconds up to {:g}", t, sim::kMaxTimeLimitS));
    if (std::find(o.time_limits_s.begin(), o.time_limits_s.begin() + static_cast<std::ptrdiff_t>(k), t) !=
        o.time_limits_s.begin() + static_cast<std::ptrdiff_t>(k))
      throw UsageError(fmt::format("--time-limits: {:g} is listed twice (expected each time limit once)", t));
  }
  if (o.episodes < 1 || o.episodes > kMaxEpisodes)
    throw UsageError(fmt::format("--episodes {}: expected 1 to {}", o.episodes, kMaxEpisodes));
  if (o.seed > std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(o.episodes))
    throw UsageError(fmt::format("--seed {}: seed + episodes must stay below 2^64", o.seed));
  if (o.jobs < 0 || o.jobs > kMaxJobs)
    throw UsageError(fmt::format("--jobs {}: expected 0 (one per core) to {}", o.jobs, kMaxJobs));
  MakePolicy(o.red, "--red");  // fail early on a bad spec
  MakePolicy(o.blue, "--blue");
}

std::vector<EvalRow> Evaluate(const EvalOptions& o, const config::Settings& settings,
                              std::vector<EpisodeRecord>* episodes) {
  CheckEvalOptions(o);
  struct Cell {
    sim::Scenario scenario;
    double time_limit_s;
  };
  std::vector<Cell> cells;
  for (const std::string& s : o.scenarios)
    for (double t : o.time_limits_s) cells.push_back({sim::ParseScenario(s), t});
  const std::size_t total = cells.size() * static_cast<std::size_t>(o.episodes);
  std::vector<EpisodeResult> results(total);
  // this rank's jobs: every one in one process, every N-th of a job of N ranks
  dist::Communicator& comm = o.comm != nullptr ? *o.comm : dist::Local();
  std::vector<std::size_t> mine;
  for (std::size_t job = static_cast<std::size_t>(comm.rank()); job < total;
       job += static_cast<std::size_t>(comm.size()))
    mine.push_back(job);
  const std::size_t count = mine.size();
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> finished{0};
  std::mutex error_mutex;
  std::string error;

  // Any exception in a worker (a bad model, bad_alloc, a numerical fault) stops
  // the others at their next episode and is rethrown here, on the calling thread.
  auto fail = [&](const std::string& what) {
    const std::lock_guard lock(error_mutex);
    if (error.empty()) error = what;
    next = count;
  };
  auto worker = [&] {
    try {
      auto red = MakePolicy(o.red, "--red");
      auto blue = MakePolicy(o.blue, "--blue");
      for (std::size_t k = next++; k < count; k = next++) {
        const std::size_t job = mine[k];
        const Cell& cell = cells[job / o.episodes];
        const std::uint64_t seed = o.seed + job % o.episodes;
        try {
          results[job] = PlayEpisode(settings, cell.scenario, cell.time_limit_s, seed, *red, *blue);
        } catch (const std::exception& ex) {
          fail(fmt::format("{} seed {}: {}", cell.scenario.Name(), seed, ex.what()));
          break;
        }
        const std::size_t done = ++finished;
        if (o.progress && done % std::max<std::size_t>(1, count / 10) == 0)
          spdlog::info("eval: {}{}/{} episodes", dist::RankPrefix(comm), done, count);
      }
    } catch (const std::exception& ex) {
      fail(ex.what());
    } catch (...) {
      fail("an unknown exception in an eval worker");
    }
  };
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t jobs =
      std::max<std::size_t>(1, std::min<std::size_t>(o.jobs > 0 ? static_cast<std::size_t>(o.jobs) : cores, count));
  // the logger registry is built on first use: build it here, before any worker
  // logs, so that its construction happens before every thread that uses it
  spdlog::default_logger_raw();
  std::vector<std::thread> threads;
  try {
    for (std::size_t t = 0; t < jobs; ++t) threads.emplace_back(worker);
  } catch (const std::system_error& ex) {  // the system refused another thread: run with those started
    if (threads.empty()) throw std::runtime_error(std::string("cannot start an eval worker thread: ") + ex.what());
    spdlog::warn("eval: {} of {} worker threads started ({})", threads.size(), jobs, ex.what());
  }
  for (std::thread& t : threads) t.join();
  if (!error.empty()) throw std::runtime_error("episode failed: " + error);
  if (comm.size() > 1) {
    const std::vector<std::string> parts = comm.GatherToRoot(PackResults(mine, results));
    if (!comm.root()) return {};
    for (int r = 1; r < comm.size(); ++r) UnpackResults(parts[r], results);
    for (std::size_t job = 0; job < total; ++job) {  // what the other ranks did not send: each job's cell and seed
      EpisodeRecord& rec = results[job].record;
      rec.scenario = cells[job / o.episodes].scenario.Name();
      rec.time_limit_s = cells[job / o.episodes].time_limit_s;
      rec.seed = o.seed + job % o.episodes;
    }
  }

  std::vector<EvalRow> rows;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    EvalRow row;
    row.scenario = cells[c].scenario.Name();
    row.time_limit_s = cells[c].time_limit_s;
    row.episodes = o.episodes;
    double duration = 0.0, win_time = 0.0, lose_time = 0.0, distance = 0.0;
    std::int64_t samples = 0;
    int survived = 0;
    for (int k = 0; k < o.episodes; ++k) {
      const EpisodeResult& r = results[c * o.episodes + k];
      const EpisodeRecord& rec = r.record;
      duration += rec.duration_s;
      distance += r.distance_sum_m;
      samples += r.distance_samples;
      bool reds_all_alive = true;
      for (const Removal& removal : rec.removals) {
        if (removal.team != sim::Team::kRed) continue;
        reds_all_alive = false;
        ++row.red_removals[static_cast<int>(removal.cause)];
        if (rec.outcome == sim::Outcome::kLose) ++row.red_removals_in_losses[static_cast<int>(removal.cause)];
      }
      survived += reds_all_alive ? 1 : 0;
      if (rec.shield_decisions >= 0) {
        row.shield_decisions = std::max<std::int64_t>(row.shield_decisions, 0) + rec.shield_decisions;
        row.shield_overrides = std::max<std::int64_t>(row.shield_overrides, 0) + rec.shield_overrides;
      }
      if (rec.outcome == sim::Outcome::kWin) {
        ++row.win;
        win_time += rec.duration_s;
      } else if (rec.outcome == sim::Outcome::kLose) {
        ++row.lose;
        lose_time += rec.duration_s;
      } else {
        ++row.standoff;
      }
    }
    row.mean_duration_s = duration / o.episodes;
    row.mean_win_time_s = row.win > 0 ? win_time / row.win : 0.0;
    row.mean_lose_time_s = row.lose > 0 ? lose_time / row.lose : 0.0;
    row.red_survival = static_cast<double>(survived) / o.episodes;
    row.mean_distance_m = samples > 0 ? distance / static_cast<double>(samples) : 0.0;
    rows.push_back(row);
  }
  if (episodes != nullptr) {
    episodes->clear();
    for (EpisodeResult& r : results) episodes->push_back(std::move(r.record));
  }
  return rows;
}

int Eval(const EvalOptions& o) {
  const config::Settings settings = ResolveSettings(o.config, o.overrides);
  CheckEvalOptions(o);
  dist::Communicator& comm = o.comm != nullptr ? *o.comm : dist::Local();
  // rank 0 owns the folder and writes every file
  std::optional<io::RunFolder> folder;
  if (comm.root()) folder = ClaimOutputFolder(o.out, {"eval", o.command_line, false, false, o.force});
  spdlog::info("eval: red {} vs blue {}, {} episode(s) per cell from seed {}", o.red, o.blue, o.episodes, o.seed);
  const auto started = std::chrono::steady_clock::now();
  std::vector<EpisodeRecord> episodes;
  const std::vector<EvalRow> rows = Evaluate(o, settings, &episodes);
  if (!comm.root()) return 0;  // rank 0 writes the files
  io::WriteFileAtomically(o.out / "winrates.json", WinratesJson(o, rows));
  io::WriteFileAtomically(o.out / "episodes.csv", EpisodesCsv(episodes));
  const std::string md = WinratesMarkdown(o, rows);
  io::WriteFileAtomically(o.out / "winrates.md", md);
  io::WriteFileAtomically(o.out / "config.toml", config::ToToml(settings));
  // one replay and one plot per scenario: its first episode at the longest time limit
  const double longest = *std::max_element(o.time_limits_s.begin(), o.time_limits_s.end());
  std::vector<std::string> replays;
  for (const std::string& name : o.scenarios) {
    auto red = MakePolicy(o.red, "--red");
    auto blue = MakePolicy(o.blue, "--blue");
    const sim::Scenario scenario = sim::ParseScenario(name);
    replays.push_back(
        RecordEngagement(settings, scenario, *red, *blue, o.seed, longest, o.out / scenario.Name(), false).replay_json);
  }
  io::WriteFileAtomically(o.out / "report.html", io::ViewerPage("Wingman evaluation: " + o.red + " vs " + o.blue,
                                                                ReportHtmlBody(o, rows), replays));
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::string report = "# Wingman evaluation\n\n" + md + "\n" + LossCausesMarkdown(rows);
  report += fmt::format(
      "\n{} episodes in {:.0f} s of wall time. Every episode replays with "
      "`wingman simulate --scenario S --red {} --blue {} --seed K --time-limit T`.\n",
      rows.size() * static_cast<std::size_t>(o.episodes), wall_s, o.red, o.blue);
  for (const std::string& name : o.scenarios) {
    const std::string s = sim::ParseScenario(name).Name();
    report += fmt::format(
        "\n## {}: first episode (seed {}, {:g} s)\n\n![{} tracks]({}/tracks.png)\n\n"
        "Browser replay: `{}/replay.html` (all of them in `report.html`); Tacview replay: `{}/replay.acmi`; "
        "trajectory: `{}/trajectory.csv`; summary: `{}/summary.json`.\n",
        s, o.seed, longest, s, s, s, s, s, s);
  }
  io::WriteFileAtomically(o.out / "report.md", report);
  folder->Finish("finished");
  std::fputs(md.c_str(), stdout);
  spdlog::info(
      "eval: wrote report.md, report.html, winrates.json, winrates.md, episodes.csv, config.toml and, per scenario, "
      "replay.html, replay.acmi and tracks.png "
      "of its first episode (seed {}, {:g} s) to {}",
      o.seed, longest, o.out.string());
  return 0;
}

Command DeclareEvalCommand(CLI::App& app, const CommandContext& context) {
  auto o = std::make_shared<EvalOptions>();
  o->command_line = context.command_line;
  o->comm = context.world;
  CLI::App* eval = app.add_subcommand(
      "eval", "Play fixed-seed episodes; write win/standoff/lose tables (winrates.json, winrates.md)");
  eval->add_option("--scenarios", o->scenarios, "Comma-separated NvM scenarios")->delimiter(',')->capture_default_str();
  eval->add_option("--red", o->red, std::string("Red policy: ") + PolicySpecHelp())->capture_default_str();
  eval->add_option("--blue", o->blue, std::string("Blue policy: ") + PolicySpecHelp())->capture_default_str();
  eval->add_option("--time-limits", o->time_limits_s, "Comma-separated time limits, s (each at most 3600)")
      ->delimiter(',')
      ->transform(DecimalNumber())
      ->capture_default_str();
  eval->add_option("--episodes", o->episodes, "Episodes per (scenario, time limit) cell")
      ->transform(DecimalInteger())
      ->capture_default_str();
  eval->add_option("--seed", o->seed, "Episode k flies seed + k")->transform(DecimalUnsigned())->capture_default_str();
  eval->add_option("--jobs", o->jobs, "Worker threads (0: one per core; at most 256)")
      ->transform(DecimalInteger())
      ->capture_default_str();
  eval->add_option("--out", o->out, "Output directory")->capture_default_str();
  eval->add_option("--config", o->config, "TOML settings file");
  eval->add_option("--set", o->overrides, "Override one setting: section.key=value (repeatable)");
  eval->add_flag("--force", o->force, kForceHelp);
  dist::Communicator* world = context.world;
  return {eval, true, [o, world] {
            return ReportErrors(
                "eval", [&] { return Eval(*o); }, *world);
          }};
}

}  // namespace wingman::cli
