#include "cli/train.h"

#include <csignal>
#include <filesystem>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "cli/errors.h"
#include "cli/number_options.h"
#include "cli/output_folder.h"
#include "cli/recipe.h"
#include "cli/simulate.h"
#include "rl/learner.h"
#include "rl/model_io.h"
#include "rl/provenance.h"
#include "rl/stage_files.h"
#include "rl/trainer.h"

namespace wingman::cli {

namespace fs = std::filesystem;

std::atomic<bool>& TrainInterrupt() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {

std::atomic<int>& InterruptSignal() {
  static std::atomic<int> signal{0};
  return signal;
}

void OnInterrupt(int signal) {
  InterruptSignal().store(signal);
  TrainInterrupt().store(true);
}

}  // namespace

int InterruptedExitCode() {
  const int signal = InterruptSignal().load();
  return 128 + (signal > 0 ? signal : SIGINT);
}

void InstallInterruptHandlers() {
  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
}

namespace {

bool Completed(const fs::path& stage_dir) {
  return fs::exists(stage_dir / "summary.json") && fs::exists(stage_dir / "model.pt");
}

}  // namespace

int InitModel(const InitModelOptions& o) {
  const config::Settings settings = ResolveSettings(o.config, o.overrides);
  try {
    rl::ParseRole(o.role);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--role: ") + e.what());
  }
  if (fs::exists(o.out) && !o.force)
    throw UsageError(
        fmt::format("{}: exists (a model file is not overwritten; expected a new file, or --force)", o.out.string()));
  rl::Learner learner(settings.learner);
  rl::StageProvenance provenance;
  provenance.stage = "init";
  provenance.settings_toml = config::ToToml(settings);
  provenance.settings_digest = rl::Digest(provenance.settings_toml);
  provenance.seed = settings.learner.seed;
  rl::SaveModel(learner.online(), o.role, o.out, rl::ProvenanceJson(provenance));
  spdlog::info("model init: {} policy with random weights (learner.seed {}) written to {}", o.role,
               settings.learner.seed, o.out.string());
  return 0;
}

int Train(const TrainOptions& o) {
  if (o.retrain_changed && o.recipe.empty())
    throw UsageError("--retrain-changed: retrains a recipe's steps; expected --recipe (and --resume)");
  if (!o.recipe.empty()) return RunRecipe(o);
  const config::Settings settings = ResolveSettings(o.config, o.overrides);
  std::vector<rl::StageSpec> stages;
  try {
    if (o.stage.empty())
      stages = rl::OneVsOneSchedule(settings.schedule);
    else if (o.stage == "multi")
      stages = rl::MultiSchedule(settings.schedule);
    else
      stages.push_back(rl::FindStage(o.stage, settings.schedule));
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--stage: ") + e.what());
  }
  const bool multi = !stages.front().scenarios.empty();
  const fs::path bait = o.bait.empty() ? fs::path(kDefaultBaitModel) : o.bait;
  auto require_model = [](const char* flag, const fs::path& p) {
    if (!fs::exists(p))
      throw UsageError(std::string(flag) + " " + p.string() +
                       ": model file not found (expected a .pt file written by wingman train)");
  };
  if (multi && !o.init.empty())
    throw UsageError("--init: multi-UAV stages start from --pursuit and --bait, not --init");
  if (!o.init.empty()) require_model("--init", o.init);
  if (multi) {
    require_model("--pursuit", o.pursuit);
    // with no roles no red flies a bait: --bait is needed only beside the roles
    if (settings.schedule.multi_roles != config::MultiRoles::kNone) require_model("--bait", bait);
  }
  // said once the usage is known good, so that a usage error stays one line
  bool note_unflown_bait = multi && settings.schedule.multi_roles == config::MultiRoles::kNone && !o.bait.empty();
  // rank 0 owns the folder; the other ranks never write there
  std::optional<io::RunFolder> folder;
  if (o.comm == nullptr || o.comm->root())
    folder = ClaimOutputFolder(o.out, {"train", o.command_line, /*trains=*/true, o.resume, o.force});
  InstallInterruptHandlers();

  // the last model of each role: the next stage of that role starts from it; in
  // multi-UAV stages the other role's flies frozen
  fs::path previous[2];
  if (multi) {
    previous[static_cast<int>(rl::Role::kPursuit)] = o.pursuit;
    previous[static_cast<int>(rl::Role::kBait)] = bait;
  }
  for (const rl::StageSpec& stage : stages) {
    const fs::path dir = stages.size() == 1 ? o.out : o.out / stage.name;
    const int role = static_cast<int>(stage.role);
    if (o.resume && Completed(dir)) {
      spdlog::info("{}: already complete in {}, skipped", stage.name, dir.string());
      previous[role] = dir / "model.pt";
      continue;
    }
    // one stage resumed must have something to resume; a schedule starts its later stages
    // (rank 0's: its Resume may be renaming checkpoint.old while another rank looks)
    const bool root = o.comm == nullptr || o.comm->root();
    if (root && o.resume && stages.size() == 1 && !fs::exists(dir / "checkpoint" / "state.json") &&
        !fs::exists(dir / "checkpoint.old" / "state.json")) {
      throw UsageError(
          fmt::format("--resume: nothing to resume in {} (no checkpoint of {}; run without --resume to start it)",
                      dir.string(), stage.name));
    }
    if (note_unflown_bait) spdlog::info("--bait {}: not flown (schedule.multi_roles = none)", o.bait.string());
    note_unflown_bait = false;
    rl::StageOptions options;
    options.out = dir;
    options.resume = o.resume;
    options.init_model = previous[role].empty() ? o.init : previous[role];
    if (multi) options.partner_model = previous[1 - role];  // TrainStage drops it with no roles
    options.interrupt = &TrainInterrupt();
    options.comm = o.comm;
    std::string against = rl::OpponentName(stage.opponent);
    for (std::size_t k = 0; k < stage.scenarios.size(); ++k)
      against += (k == 0 ? " in " : ",") + stage.scenarios[k].Name();
    spdlog::info("{}: {} env steps vs {} ({}), writing to {}", stage.name, stage.env_steps, against,
                 config::AlgorithmName(settings.learner.algorithm), dir.string());
    const rl::StageResult result = rl::TrainStage(settings, stage, options);
    if (!result.completed) {
      if (folder) folder->Finish("interrupted");
      return InterruptedExitCode();
    }
    previous[role] = result.model;
  }
  if (folder) folder->Finish("finished");
  if (stages.size() > 1 && settings.schedule.multi_roles == config::MultiRoles::kNone) {
    spdlog::info("train: schedule complete; final model {} (pursuit; no bait with no roles)", previous[0].string());
  } else if (stages.size() > 1) {
    spdlog::info("train: schedule complete; final models {} (pursuit) and {} (bait)", previous[0].string(),
                 previous[1].string());
  }
  return 0;
}

Command DeclareTrainCommand(CLI::App& app, const CommandContext& context) {
  auto o = std::make_shared<TrainOptions>();
  auto seed = std::make_shared<std::string>();
  o->command_line = context.command_line;
  o->comm = context.world;
  CLI::App* train = app.add_subcommand(
      "train",
      "Train the red learner: one stage (--stage), the whole 1v1 schedule, or the multi-UAV turns (--stage multi)");
  train->add_option("--config", o->config, "TOML settings file, e.g. configs/paper.toml or configs/quick.toml");
  train->add_option("--set", o->overrides, "Override one setting: section.key=value (repeatable)");
  CLI::Option* stage = train->add_option(
      "--stage", o->stage,
      "One stage: pursuit-straight, pursuit-circle, pursuit-random, pursuit-mixed, pursuit-matrix, bait-..., "
      "multi-pursuit, multi-bait; or multi (every multi-UAV turn); default: the whole 1v1 schedule");
  train->add_option("--out", o->out, "Output directory (one subdirectory per stage for the whole schedule)")
      ->capture_default_str();
  CLI::Option* init = train->add_option("--init", o->init, "Start from this model file instead of random weights");
  CLI::Option* pursuit =
      train->add_option("--pursuit", o->pursuit, "Multi-UAV stages: the pursuit model to start from / fly frozen")
          ->capture_default_str();
  CLI::Option* bait =
      train->add_option("--bait", o->bait,
                        std::string("Multi-UAV stages: the bait model to start from / fly frozen (default ") +
                            kDefaultBaitModel + "; not needed with schedule.multi_roles = none)");
  train
      ->add_option("--recipe", o->recipe,
                   "Every stage from random weights to the shipped team, one folder each under --out, then the choice "
                   "between candidates on validation seeds (docs/recipe.md): team")
      ->excludes(stage)
      ->excludes(init)
      ->excludes(pursuit)
      ->excludes(bait);
  train->add_option("--seed", *seed, "The training seed (learner.seed)")->transform(DecimalInteger());
  CLI::Option* resume = train->add_flag("--resume", o->resume,
                                        "Continue a killed run from its checkpoint (completed stages are skipped)");
  train->add_flag("--force", o->force, kForceHelp)->excludes(resume);
  train
      ->add_flag("--retrain-changed", o->retrain_changed,
                 "With --recipe and --resume: the finished steps trained under other settings, and the steps that "
                 "start from them, train again (their folders move aside to FOLDER.old-<time>)")
      ->needs(resume);
  dist::Communicator* world = context.world;
  return {train, true, [o, seed, world] {
            if (!seed->empty()) o->overrides.push_back("learner.seed=" + *seed);
            return ReportErrors(
                "train", [&] { return Train(*o); }, *world);
          }};
}

}  // namespace wingman::cli
