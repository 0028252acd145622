#include "cli/simulate.h"

#include <cmath>
#include <limits>
#include <memory>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "cli/errors.h"
#include "cli/number_options.h"
#include "cli/output_folder.h"
#include "cli/policy_spec.h"
#include "io/atomic_file.h"
#include "io/plot.h"
#include "io/recording_files.h"
#include "sim/engagement.h"
#include "sim/reward.h"
#include "sim/scenario.h"

namespace wingman::cli {

config::Settings ResolveSettings(const std::filesystem::path& config_file, const std::vector<std::string>& overrides) {
  config::Settings settings = config_file.empty() ? config::Settings{} : config::LoadSettings(config_file);
  for (const std::string& o : overrides) config::ApplyOverride(settings, o);
  return settings;
}

namespace {

/// Each red UAV's pursuit shaping against the blue its policy assigned it at the
/// last decision (a team policy), else its nearest live blue: the "real-time
/// reward" under the tracks (paper Fig. 10, 12). NaN once removed. `red` is null
/// before the first decision, when no policy has assigned anything yet.
std::vector<double> RedPursuitRewards(const sim::Engagement& e, const sim::Policy* red) {
  std::vector<double> values;
  for (int r : e.TeamIds(sim::Team::kRed)) {
    int target = red ? red->AssignedTarget(r) : -1;
    if (target >= 0 && !e.uav(target).alive) target = -1;
    if (target < 0 && e.uav(r).alive) target = sim::NearestOpponent(e, r);
    values.push_back(e.uav(r).alive && target >= 0
                         ? sim::PursuitShaping(e.uav(r).state, e.uav(target).state, e.model().pursuit,
                                               e.model().flight.speed_max_mps)
                         : std::numeric_limits<double>::quiet_NaN());
  }
  return values;
}

/// What both policies had decided at `t_s` (their last decision).
sim::DecisionLabels LabelsOf(const sim::Engagement& e, const sim::Policy& red, const sim::Policy& blue, double t_s) {
  sim::DecisionLabels labels;
  labels.t_s = t_s;
  for (int i = 0; i < e.uav_count(); ++i) {
    const sim::Policy& p = e.uav(i).team == sim::Team::kRed ? red : blue;
    labels.target.push_back(p.AssignedTarget(i));
    labels.role.push_back(p.AssignedRole(i));
  }
  return labels;
}

}  // namespace

RecordedEngagement RecordEngagement(const config::Settings& settings, const sim::Scenario& scenario, sim::Policy& red,
                                    sim::Policy& blue, std::uint64_t seed, double time_limit_s,
                                    const std::filesystem::path& dir, bool verbose) {
  io::EnsureDirectory(dir);
  sim::Recording recording;
  sim::Engagement engagement(settings.model, scenario, time_limit_s, seed, &recording);
  for (int r : engagement.TeamIds(sim::Team::kRed))
    recording.series_names.push_back(engagement.UavName(r) + " pursuit reward");
  recording.series_values.push_back(RedPursuitRewards(engagement, nullptr));
  double next_progress_s = 60.0;
  double decided_at_s = 0.0;  // the policies decided the period that just ended at this time
  sim::RunEngagement(engagement, red, blue, seed, [&](const sim::Engagement& e) {
    recording.series_values.push_back(RedPursuitRewards(e, &red));
    recording.labels.push_back(LabelsOf(e, red, blue, decided_at_s));
    decided_at_s = e.time_s();
    if (!verbose) return;
    for (const sim::Event& ev : e.LastStepEvents())
      spdlog::info("t={:6.1f} s  {} {}{}", ev.t_s, e.UavName(ev.target), sim::EventKindName(ev.kind),
                   ev.by >= 0 && ev.kind == sim::EventKind::kInterception ? " by " + e.UavName(ev.by) : "");
    if (e.time_s() >= next_progress_s - 1e-9) {
      spdlog::info("t={:6.1f} s  red alive {}, blue alive {}", e.time_s(), e.AliveCount(sim::Team::kRed),
                   e.AliveCount(sim::Team::kBlue));
      next_progress_s += 60.0;
    }
  });
  const io::ReplayInfo info{scenario.Name(),
                            io::ReplayTitle(scenario.Name(), red.Name(), blue.Name(), seed, time_limit_s), red.Name(),
                            blue.Name()};
  const RecordedEngagement recorded{engagement.outcome(),
                                    io::WriteRecordingFiles(dir, recording, settings.model, info)};
  io::PlotTracks3d(recording, dir / "tracks.png");
  if (verbose) {
    spdlog::info(
        "outcome {} after {:.1f} s; wrote summary.json, trajectory.csv, replay.acmi, replay.html, tracks.png, "
        "config.toml to {}",
        sim::OutcomeName(engagement.outcome()), engagement.time_s(), dir.string());
  }
  if (engagement.numerical_fault()) {
    throw std::runtime_error("numerical fault: " + engagement.fault_message() +
                             " (outputs up to the fault were written to " + dir.string() + ")");
  }
  return recorded;
}

int Simulate(const SimulateOptions& o) {
  sim::Scenario scenario;
  try {
    scenario = sim::ParseScenario(o.scenario);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--scenario: ") + e.what());
  }
  if (!(o.time_limit_s > 0.0) || !(o.time_limit_s <= sim::kMaxTimeLimitS))
    throw UsageError(fmt::format("--time-limit {}: expected a positive number of seconds, at most {:g}", o.time_limit_s,
                                 sim::kMaxTimeLimitS));
  const config::Settings settings = ResolveSettings(o.config, o.overrides);
  auto red = MakePolicy(o.red, "--red");
  auto blue = MakePolicy(o.blue, "--blue");
  io::RunFolder folder = ClaimOutputFolder(o.out, {"simulate", o.command_line, false, false, o.force});

  spdlog::info("simulate {}: red {} vs blue {}, seed {}, time limit {} s", scenario.Name(), red->Name(), blue->Name(),
               o.seed, o.time_limit_s);
  io::WriteFileAtomically(o.out / "config.toml", config::ToToml(settings));
  RecordEngagement(settings, scenario, *red, *blue, o.seed, o.time_limit_s, o.out, true);
  folder.Finish("finished");
  return 0;
}

Command DeclareSimulateCommand(CLI::App& app, const CommandContext& context) {
  auto o = std::make_shared<SimulateOptions>();
  o->command_line = context.command_line;
  CLI::App* simulate = app.add_subcommand(
      "simulate", "Fly one engagement; write summary.json, trajectory.csv, replay.acmi and tracks.png");
  simulate->add_option("--scenario", o->scenario, "Team sizes NvM (red v blue), e.g. 1v1, 2v1, 2v2, 3v2")
      ->capture_default_str();
  simulate->add_option("--red", o->red, std::string("Red policy: ") + PolicySpecHelp())->capture_default_str();
  simulate->add_option("--blue", o->blue, std::string("Blue policy: ") + PolicySpecHelp())->capture_default_str();
  simulate->add_option("--seed", o->seed, "Seed of the initialisation and of every random stream")
      ->transform(DecimalUnsigned())
      ->capture_default_str();
  simulate->add_option("--time-limit", o->time_limit_s, "Time limit, s (at most 3600)")
      ->transform(DecimalNumber())
      ->capture_default_str();
  simulate->add_option("--out", o->out, "Output directory")->capture_default_str();
  simulate->add_option("--config", o->config,
                       "TOML settings file (default: built-in defaults, as configs/default.toml)");
  simulate->add_option("--set", o->overrides, "Override one setting: section.key=value (repeatable)");
  simulate->add_flag("--force", o->force, kForceHelp);
  return {simulate, false, [o] { return ReportErrors("simulate", [&] { return Simulate(*o); }); }};
}

}  // namespace wingman::cli
