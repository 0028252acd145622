#include "cli/compare.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/errors.h"
#include "cli/eval.h"
#include "cli/number_options.h"
#include "cli/output_folder.h"
#include "cli/simulate.h"
#include "cli/train.h"
#include "io/atomic_file.h"
#include "io/plot.h"
#include "rl/stage_files.h"
#include "rl/trainer.h"

namespace wingman::cli {

namespace fs = std::filesystem;

namespace {

// The opponents a stage's greedy policy is judged against: the stage's own, or
// for the mixed stage each of its three targets in turn.
std::vector<std::string> GreedyOpponents(rl::Opponent opponent) {
  if (opponent == rl::Opponent::kMixed) return {"straight", "circle", "random"};
  return {rl::OpponentName(opponent)};
}

// Every snapshot of one run flown greedily: `episodes` 1v1 episodes seeded from
// `seed` at the stage's time limit, split over its opponents (each its own seeds).
// A run finished before snapshots existed has none: no curve, with a warning.
std::vector<GreedyPoint> GreedyCurve(const config::Settings& settings, const rl::StageSpec& stage, const fs::path& run,
                                     int episodes, std::uint64_t seed) {
  std::vector<GreedyPoint> curve;
  if (!fs::exists(run / "snapshots.csv")) {
    spdlog::warn("compare: {} has no snapshots.csv (trained before snapshots, or without them): no greedy curve for it",
                 run.string());
    return curve;
  }
  const std::vector<std::string> blues = GreedyOpponents(stage.opponent);
  for (const rl::SnapshotRow& snap : rl::ReadSnapshots(run / "snapshots.csv")) {
    GreedyPoint p{snap.env_steps, snap.wall_s};
    std::uint64_t next_seed = seed;
    for (std::size_t b = 0; b < blues.size(); ++b) {
      EvalOptions e;
      e.scenarios = {"1v1"};
      e.red = fmt::format("{}:{}", rl::RoleName(stage.role), snap.file.string());
      e.blue = blues[b];
      e.time_limits_s = {settings.schedule.episode_time_limit_s};
      e.episodes = episodes / static_cast<int>(blues.size()) + (b < episodes % blues.size() ? 1 : 0);
      e.seed = next_seed;
      e.progress = false;
      next_seed += static_cast<std::uint64_t>(e.episodes);
      if (e.episodes == 0) continue;
      const EvalRow row = Evaluate(e, settings).front();
      p.win += row.win;
      p.standoff += row.standoff;
      p.lose += row.lose;
    }
    curve.push_back(p);
  }
  return curve;
}

std::string GreedyCsv(const std::vector<GreedyPoint>& curve) {
  std::string text = "env_steps,wall_s,win,standoff,lose\n";
  for (const GreedyPoint& p : curve)
    text += fmt::format("{},{:.3f},{},{},{}\n", p.env_steps, p.wall_s, p.win, p.standoff, p.lose);
  return text;
}

// One algorithm's runs (one per training seed), what the tables and plots read.
struct AlgorithmRuns {
  std::string name;
  std::vector<rl::StageResult> results;
  std::vector<std::vector<GreedyPoint>> greedy;  // per seed
};

rl::StageResult FinishedResult(const fs::path& summary_json) {
  std::ifstream in(summary_json);
  const auto j = nlohmann::json::parse(in);
  rl::StageResult r;
  r.completed = true;
  r.env_steps = j["env_steps"];
  r.updates = j["updates"];
  r.wall_s = j["wall_s"];
  r.mean_reward_last100 = j["mean_reward_last100"];
  r.win_rate_last100 = j["win_rate_last100"];
  return r;
}

}  // namespace

std::vector<std::pair<double, double>> MeanGreedyCurve(const std::vector<std::vector<GreedyPoint>>& curves,
                                                       bool by_wall, int episodes, std::int64_t every) {
  std::map<std::int64_t, std::vector<const GreedyPoint*>> periods;
  std::size_t seeds = 0;
  for (const auto& g : curves) {
    if (g.empty()) continue;
    ++seeds;
    for (const GreedyPoint& p : g) periods[p.env_steps / every].push_back(&p);  // the last one of a period counts
  }
  std::vector<std::pair<double, double>> curve;
  for (const auto& [period, points] : periods) {
    if (points.size() < seeds) continue;
    double wall = 0.0, wins = 0.0;
    for (const GreedyPoint* p : points) {
      wall += p->wall_s;
      wins += p->win;
    }
    const double k = static_cast<double>(points.size());
    curve.emplace_back(by_wall ? wall / k : static_cast<double>(period * every), wins / k / episodes);
  }
  return curve;
}

int Compare(const CompareOptions& o) {
  config::Settings base = ResolveSettings(o.config, o.overrides);
  rl::StageSpec stage;
  std::vector<config::Algorithm> algorithms;
  try {
    stage = rl::FindStage(o.stage, base.schedule);
    for (const std::string& a : o.algorithms) algorithms.push_back(config::ParseAlgorithm(a));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (o.steps < 0) throw UsageError(fmt::format("--steps {}: expected a positive number of env steps", o.steps));
  if (o.seeds < 1 || o.seeds > 100)
    throw UsageError(fmt::format("--seeds {}: expected 1 to 100 training seeds", o.seeds));
  if (o.eval_episodes < 0 || o.eval_episodes > kMaxEpisodes)
    throw UsageError(
        fmt::format("--eval-episodes {}: expected 0 (no greedy curves) to {}", o.eval_episodes, kMaxEpisodes));
  if (o.snapshots < 1 || o.snapshots > 1000)
    throw UsageError(fmt::format("--snapshots {}: expected 1 to 1000", o.snapshots));
  const bool greedy = o.eval_episodes > 0;
  const std::int64_t steps = o.steps > 0 ? o.steps : stage.env_steps;
  const std::int64_t every = std::max<std::int64_t>(1, steps / o.snapshots);
  if (greedy && !stage.scenarios.empty())
    throw UsageError(
        fmt::format("--stage {}: greedy curves are for the 1v1 stages (expected --eval-episodes 0 for a "
                    "multi-UAV stage)",
                    stage.name));
  if (o.steps > 0) stage.env_steps = o.steps;
  if (!o.init.empty() && !fs::exists(o.init)) throw UsageError("--init " + o.init.string() + ": model file not found");
  io::RunFolder folder = ClaimOutputFolder(o.out, {"compare", o.command_line, /*trains=*/true, o.resume, o.force});
  InstallInterruptHandlers();

  std::vector<AlgorithmRuns> all;
  nlohmann::ordered_json table = nlohmann::ordered_json::array();
  std::string md = fmt::format(
      "Task `{}`, {} env steps per run, training seeds {}..{}; reward = mean episode reward of "
      "the last 100 training episodes\n\n",
      stage.name, stage.env_steps, base.learner.seed, base.learner.seed + o.seeds - 1);
  md +=
      "| algorithm | seed | environments | env steps | updates | wall time | env steps/s | final mean reward | final "
      "win rate |\n";
  md += "|---|---|---|---|---|---|---|---|---|\n";
  for (const config::Algorithm a : algorithms) {
    AlgorithmRuns runs{config::AlgorithmName(a), {}, {}};
    for (int k = 0; k < o.seeds; ++k) {
      config::Settings s = base;
      s.learner.algorithm = a;
      s.learner.seed = base.learner.seed + static_cast<std::uint64_t>(k);
      if (greedy) s.schedule.snapshot_every_steps = every;
      rl::StageOptions so;
      so.out = o.seeds == 1 ? o.out / runs.name : o.out / runs.name / fmt::format("seed-{}", s.learner.seed);
      so.resume = o.resume;
      so.init_model = o.init;
      so.interrupt = &TrainInterrupt();
      rl::StageResult r;
      if (o.resume && fs::exists(so.out / "summary.json")) {
        r = FinishedResult(so.out / "summary.json");
        spdlog::info("compare: {} (seed {}) already complete, reusing {}", runs.name, s.learner.seed, so.out.string());
      } else {
        spdlog::info("compare: training {} (seed {}) on {} for {} env steps", runs.name, s.learner.seed, stage.name,
                     stage.env_steps);
        r = rl::TrainStage(s, stage, so);
        if (!r.completed) {
          folder.Finish("interrupted");
          return InterruptedExitCode();
        }
      }
      const int envs = config::UsesManyEnvs(a) ? static_cast<int>(s.learner.environments) : 1;
      nlohmann::ordered_json row = {{"algorithm", runs.name},
                                    {"seed", s.learner.seed},
                                    {"environments", envs},
                                    {"env_steps", r.env_steps},
                                    {"updates", r.updates},
                                    {"wall_s", r.wall_s},
                                    {"mean_reward_last100", r.mean_reward_last100},
                                    {"win_rate_last100", r.win_rate_last100}};
      if (greedy) {
        spdlog::info("compare: flying {}'s snapshots greedily, {} episodes each from seed {}", runs.name,
                     o.eval_episodes, o.eval_seed);
        runs.greedy.push_back(GreedyCurve(s, stage, so.out, o.eval_episodes, o.eval_seed));
        io::WriteFileAtomically(so.out / "greedy.csv", GreedyCsv(runs.greedy.back()));
        nlohmann::ordered_json points = nlohmann::ordered_json::array();
        for (const GreedyPoint& p : runs.greedy.back())
          points.push_back({{"env_steps", p.env_steps},
                            {"wall_s", p.wall_s},
                            {"win", p.win},
                            {"standoff", p.standoff},
                            {"lose", p.lose}});
        row["greedy"] = points;
      }
      md += fmt::format("| {} | {} | {} | {} | {} | {:.0f} s | {:.0f} | {:.2f} | {:.0f}% |\n", runs.name,
                        s.learner.seed, envs, r.env_steps, r.updates, r.wall_s, r.env_steps / std::max(r.wall_s, 1e-9),
                        r.mean_reward_last100, 100.0 * r.win_rate_last100);
      table.push_back(row);
      runs.results.push_back(r);
    }
    all.push_back(std::move(runs));
  }

  std::vector<std::string> names;
  std::vector<std::vector<std::pair<double, double>>> by_steps, by_wall, greedy_steps, greedy_wall;
  for (const AlgorithmRuns& runs : all) {
    names.push_back(runs.name);
    // the training reward of the first seed's run (as before several seeds)
    const fs::path first =
        o.seeds == 1 ? o.out / runs.name : o.out / runs.name / fmt::format("seed-{}", base.learner.seed);
    const auto points = rl::ReadMetrics(first / "metrics.csv");
    by_steps.push_back(rl::MovingAverage(points, false, 100));
    by_wall.push_back(rl::MovingAverage(points, true, 100));
    if (greedy) {
      greedy_steps.push_back(MeanGreedyCurve(runs.greedy, false, o.eval_episodes, every));
      greedy_wall.push_back(MeanGreedyCurve(runs.greedy, true, o.eval_episodes, every));
    }
  }
  io::PlotSeries(o.out / "compare_steps.png", stage.name + ": mean episode reward (100 episodes)", "environment steps",
                 "episode reward", names, by_steps);
  io::PlotSeries(o.out / "compare_wall.png", stage.name + ": mean episode reward (100 episodes)", "wall-clock time (s)",
                 "episode reward", names, by_wall);
  if (greedy) {
    const std::string title = fmt::format("{}: greedy win rate, {} held-out episodes, mean of {} seed(s)", stage.name,
                                          o.eval_episodes, o.seeds);
    io::PlotSeries(o.out / "compare_greedy_steps.png", title, "environment steps", "win rate", names, greedy_steps);
    io::PlotSeries(o.out / "compare_greedy_wall.png", title, "wall-clock time (s)", "win rate", names, greedy_wall);
    const std::vector<std::string> blues = GreedyOpponents(stage.opponent);
    md += fmt::format(
        "\nGreedy policy at the end of each run, {} episodes against {} at {:.0f} s, seeds {}..{} (held out): "
        "red's win / standoff / lose per training seed, and the mean\n\n",
        o.eval_episodes, fmt::join(blues, ", "), base.schedule.episode_time_limit_s, o.eval_seed,
        o.eval_seed + static_cast<std::uint64_t>(o.eval_episodes) - 1);
    md += "| algorithm | per seed | mean win |\n|---|---|---|\n";
    for (const AlgorithmRuns& runs : all) {
      std::vector<std::string> cells;
      double wins = 0.0;
      for (const auto& g : runs.greedy) {
        if (g.empty()) continue;  // (no snapshots: warned above)
        cells.push_back(fmt::format("{}/{}/{}", g.back().win, g.back().standoff, g.back().lose));
        wins += g.back().win;
      }
      const std::string mean =
          cells.empty() ? "–"
                        : fmt::format("{:.0f}%", 100.0 * wins / (static_cast<double>(cells.size()) * o.eval_episodes));
      md += fmt::format("| {} | {} | {} |\n", runs.name, fmt::join(cells, ", "), mean);
    }
  }
  io::WriteFileAtomically(o.out / "compare.json",
                          nlohmann::ordered_json{{"stage", stage.name}, {"rows", table}}.dump(2) + "\n");
  io::WriteFileAtomically(o.out / "compare.md", md);
  folder.Finish("finished");
  std::fputs(md.c_str(), stdout);
  spdlog::info("compare: wrote compare.md, compare.json and the plots to {}", o.out.string());
  return 0;
}

Command DeclareCompareCommand(CLI::App& app, const CommandContext& context) {
  auto o = std::make_shared<CompareOptions>();
  o->command_line = context.command_line;
  CLI::App* compare = app.add_subcommand(
      "compare",
      "Train DQN, Double DQN, Double DQN + PER and MEADDQN + PER on one task; plot and tabulate (paper Fig. 9)");
  compare->add_option("--config", o->config, "TOML settings file");
  compare->add_option("--set", o->overrides, "Override one setting: section.key=value (repeatable)");
  compare->add_option("--stage", o->stage, "The task, a stage name")->capture_default_str();
  compare->add_option("--steps", o->steps, "Env steps per algorithm (default: the stage's budget)")
      ->transform(DecimalInteger());
  compare->add_option("--algorithms", o->algorithms, "Comma-separated algorithms")
      ->delimiter(',')
      ->capture_default_str();
  compare->add_option("--init", o->init, "Start every algorithm from this model file");
  compare->add_option("--out", o->out, "Output directory")->capture_default_str();
  CLI::Option* resume =
      compare->add_flag("--resume", o->resume, "Reuse finished algorithms and resume an interrupted one");
  compare->add_flag("--force", o->force, kForceHelp)->excludes(resume);
  compare->add_option("--seeds", o->seeds, "Training seeds per algorithm (learner.seed, +1, ...)")
      ->transform(DecimalInteger())
      ->capture_default_str();
  compare
      ->add_option("--eval-episodes", o->eval_episodes,
                   "Greedy episodes per snapshot on held-out seeds (0: no greedy curves)")
      ->transform(DecimalInteger())
      ->capture_default_str();
  compare->add_option("--eval-seed", o->eval_seed, "The greedy episodes' first seed")
      ->transform(DecimalInteger())
      ->capture_default_str();
  compare->add_option("--snapshots", o->snapshots, "Greedy points per run")
      ->transform(DecimalInteger())
      ->capture_default_str();
  return {compare, false, [o] { return ReportErrors("compare", [&] { return Compare(*o); }); }};
}

}  // namespace wingman::cli
