#include "cli/compare.h"

#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "cli/errors.h"
#include "cli/simulate.h"
#include "cli/train.h"
#include "io/atomic_file.h"
#include "io/plot.h"
#include "rl/trainer.h"

namespace wingman::cli {

namespace fs = std::filesystem;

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
  if (o.steps > 0) stage.env_steps = o.steps;
  if (!o.init.empty() && !fs::exists(o.init)) throw UsageError("--init " + o.init.string() + ": model file not found");
  io::EnsureDirectory(o.out);
  InstallInterruptHandlers();

  std::vector<std::string> names;
  std::vector<std::vector<std::pair<double, double>>> by_steps, by_wall;
  nlohmann::ordered_json table = nlohmann::ordered_json::array();
  std::string md = fmt::format("Task `{}`, {} env steps per algorithm, seed {}; reward = mean episode reward of the last 100 episodes\n\n",
                               stage.name, stage.env_steps, base.learner.seed);
  md += "| algorithm | environments | env steps | updates | wall time | env steps/s | final mean reward | final win rate |\n";
  md += "|---|---|---|---|---|---|---|---|\n";
  for (const config::Algorithm a : algorithms) {
    const std::string algorithm = config::AlgorithmName(a);
    config::Settings s = base;
    s.learner.algorithm = a;
    rl::StageOptions so;
    so.out = o.out / algorithm;
    so.resume = o.resume;
    so.init_model = o.init;
    so.interrupt = &TrainInterrupt();
    const bool done = o.resume && fs::exists(so.out / "summary.json");
    rl::StageResult r;
    if (done) {
      std::ifstream in(so.out / "summary.json");
      const auto j = nlohmann::json::parse(in);
      r.completed = true;
      r.env_steps = j["env_steps"];
      r.updates = j["updates"];
      r.wall_s = j["wall_s"];
      r.mean_reward_last100 = j["mean_reward_last100"];
      r.win_rate_last100 = j["win_rate_last100"];
      spdlog::info("compare: {} already complete, reusing {}", algorithm, so.out.string());
    } else {
      spdlog::info("compare: training {} on {} for {} env steps", algorithm, stage.name, stage.env_steps);
      r = rl::TrainStage(s, stage, so);
      if (!r.completed) return 130;
    }
    const auto points = rl::ReadMetrics(so.out / "metrics.csv");
    names.push_back(algorithm);
    by_steps.push_back(rl::MovingAverage(points, false, 100));
    by_wall.push_back(rl::MovingAverage(points, true, 100));
    const int envs = config::UsesManyEnvs(a) ? static_cast<int>(s.learner.environments) : 1;
    md += fmt::format("| {} | {} | {} | {} | {:.0f} s | {:.0f} | {:.2f} | {:.0f}% |\n", algorithm, envs, r.env_steps,
                      r.updates, r.wall_s, r.env_steps / std::max(r.wall_s, 1e-9), r.mean_reward_last100,
                      100.0 * r.win_rate_last100);
    table.push_back({{"algorithm", algorithm}, {"environments", envs}, {"env_steps", r.env_steps},
                     {"updates", r.updates}, {"wall_s", r.wall_s}, {"mean_reward_last100", r.mean_reward_last100},
                     {"win_rate_last100", r.win_rate_last100}});
  }
  io::PlotSeries(o.out / "compare_steps.png", stage.name + ": mean episode reward (100 episodes)", "environment steps",
                 "episode reward", names, by_steps);
  io::PlotSeries(o.out / "compare_wall.png", stage.name + ": mean episode reward (100 episodes)", "wall-clock time (s)",
                 "episode reward", names, by_wall);
  io::WriteFileAtomically(o.out / "compare.json", nlohmann::ordered_json{{"stage", stage.name}, {"rows", table}}.dump(2) + "\n");
  io::WriteFileAtomically(o.out / "compare.md", md);
  std::fputs(md.c_str(), stdout);
  spdlog::info("compare: wrote compare.md, compare.json, compare_steps.png, compare_wall.png to {}", o.out.string());
  return 0;
}

}  // namespace wingman::cli
