// wingman: the command-line entry point.
#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "cli/errors.h"
#include "cli/eval.h"
#include "cli/ladder.h"
#include "cli/number_options.h"
#include "cli/policy_spec.h"
#include "cli/simulate.h"
#include "dist/mpi.h"
#include "rl/provenance.h"
#ifdef WINGMAN_WITH_TORCH
#include "cli/compare.h"
#include "cli/train.h"
#endif

int main(int argc, char** argv) {
  using wingman::cli::DecimalInteger;
  using wingman::cli::DecimalNumber;
  using wingman::cli::DecimalUnsigned;
  // Two spinning OpenMP pools (the learner's and the actors') fight on a small
  // machine; a passive wait policy must be in the environment before libgomp
  // starts, so training re-executes itself once with it set.
  if (argc > 1 && (std::string(argv[1]) == "train" || std::string(argv[1]) == "compare") &&
      std::getenv("OMP_WAIT_POLICY") == nullptr) {
    setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
    execv("/proc/self/exe", argv);  // returns only on failure: then run as we are
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt("wingman"));
  spdlog::set_pattern("[%H:%M:%S] %v");
  // a rank of an MPI job (started by mpirun) joins it here; otherwise one process
  wingman::dist::Communicator* world = nullptr;
  try {
    world = &wingman::dist::JoinJob(&argc, &argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wingman: error: %s\n", e.what());
    return 1;
  }
  if (!world->root()) spdlog::set_level(spdlog::level::warn);  // rank 0 reports progress

  CLI::App app{"Wingman: multi-UAV pursuit-evasion games with deep reinforcement learning"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "wingman 0.1.0");
  app.footer(
      "Exit codes: 0 done; 1 an error; 2 a usage error, or an output folder refused (it holds another run: "
      "see --resume, --force); 75 the output folder is in use by another run; 128 + N a training stopped by "
      "signal N (130 SIGINT, 143 SIGTERM) after saving its checkpoint (--resume continues it). "
      "Output folders, locks and manifests: docs/run-folders.md\n");
  // the command line as given, for each run's manifest (wingman-run.json)
  const std::vector<std::string> command_line(argv + 1, argv + argc);
  const char* force_help = "Replace the earlier run in --out: its files move aside to a sibling OUT.old-<time>";

  wingman::cli::SimulateOptions sim_options;
  CLI::App* simulate = app.add_subcommand(
      "simulate", "Fly one engagement; write summary.json, trajectory.csv, replay.acmi and tracks.png");
  simulate->add_option("--scenario", sim_options.scenario, "Team sizes NvM (red v blue), e.g. 1v1, 2v1, 2v2, 3v2")
      ->capture_default_str();
  simulate->add_option("--red", sim_options.red, std::string("Red policy: ") + wingman::cli::PolicySpecHelp())
      ->capture_default_str();
  simulate->add_option("--blue", sim_options.blue, std::string("Blue policy: ") + wingman::cli::PolicySpecHelp())
      ->capture_default_str();
  simulate->add_option("--seed", sim_options.seed, "Seed of the initialisation and of every random stream")
      ->transform(DecimalUnsigned())
      ->capture_default_str();
  simulate->add_option("--time-limit", sim_options.time_limit_s, "Time limit, s (at most 3600)")
      ->transform(DecimalNumber())
      ->capture_default_str();
  simulate->add_option("--out", sim_options.out, "Output directory")->capture_default_str();
  simulate->add_option("--config", sim_options.config,
                       "TOML settings file (default: built-in defaults, as configs/default.toml)");
  simulate->add_option("--set", sim_options.overrides, "Override one setting: section.key=value (repeatable)");
  simulate->add_flag("--force", sim_options.force, force_help);

  wingman::cli::EvalOptions eval_options;
  CLI::App* eval = app.add_subcommand(
      "eval", "Play fixed-seed episodes; write win/standoff/lose tables (winrates.json, winrates.md)");
  eval->add_option("--scenarios", eval_options.scenarios, "Comma-separated NvM scenarios")
      ->delimiter(',')
      ->capture_default_str();
  eval->add_option("--red", eval_options.red, std::string("Red policy: ") + wingman::cli::PolicySpecHelp())
      ->capture_default_str();
  eval->add_option("--blue", eval_options.blue, std::string("Blue policy: ") + wingman::cli::PolicySpecHelp())
      ->capture_default_str();
  eval->add_option("--time-limits", eval_options.time_limits_s, "Comma-separated time limits, s (each at most 3600)")
      ->delimiter(',')
      ->transform(DecimalNumber())
      ->capture_default_str();
  eval->add_option("--episodes", eval_options.episodes, "Episodes per (scenario, time limit) cell")
      ->transform(DecimalInteger())
      ->capture_default_str();
  eval->add_option("--seed", eval_options.seed, "Episode k flies seed + k")
      ->transform(DecimalUnsigned())
      ->capture_default_str();
  eval->add_option("--jobs", eval_options.jobs, "Worker threads (0: one per core; at most 256)")
      ->transform(DecimalInteger())
      ->capture_default_str();
  eval->add_option("--out", eval_options.out, "Output directory")->capture_default_str();
  eval->add_option("--config", eval_options.config, "TOML settings file");
  eval->add_option("--set", eval_options.overrides, "Override one setting: section.key=value (repeatable)");
  eval->add_flag("--force", eval_options.force, force_help);

  wingman::cli::LadderOptions ladder_options;
  CLI::App* ladder = wingman::cli::DeclareLadderCommand(app, ladder_options, force_help);

  std::filesystem::path config_file;
  std::vector<std::string> config_overrides;
  CLI::App* config = app.add_subcommand("config", "Print the effective settings (every key, with its unit) as TOML");
  config->add_option("--config", config_file, "TOML settings file (default: built-in defaults)");
  config->add_option("--set", config_overrides, "Override one setting: section.key=value (repeatable)");

  std::filesystem::path model_file;
  CLI::App* model = app.add_subcommand("model", "Inspect a model file");
  model->require_subcommand(1);
  CLI::App* model_info =
      model->add_subcommand("info",
                            "Print a model's sizes and provenance: each stage of its chain from random weights "
                            "(commit, seed, settings digest, steps, wall time, parent)");
  model_info->add_option("file", model_file, "The model file")->required();

#ifdef WINGMAN_WITH_TORCH
  wingman::cli::InitModelOptions init_options;
  CLI::App* model_init = model->add_subcommand(
      "init",
      "Write a network with the settings' seeded random weights and no training (an ablation: what training adds)");
  model_init->add_option("--config", init_options.config,
                         "TOML settings file (learner.hidden, learner.observation, learner.seed)");
  model_init->add_option("--set", init_options.overrides, "Override one setting: section.key=value (repeatable)");
  model_init->add_option("--role", init_options.role, "pursuit or bait")->capture_default_str();
  model_init->add_option("--out", init_options.out, "The model file to write")->required();
  model_init->add_flag("--force", init_options.force, "Replace the file if it exists");
  std::string init_seed;
  model_init->add_option("--seed", init_seed, "The seed of the weights (learner.seed)")->transform(DecimalInteger());
  wingman::cli::TrainOptions train_options;
  CLI::App* train = app.add_subcommand(
      "train",
      "Train the red learner: one stage (--stage), the whole 1v1 schedule, or the multi-UAV turns (--stage multi)");
  train->add_option("--config", train_options.config,
                    "TOML settings file, e.g. configs/paper.toml or configs/quick.toml");
  train->add_option("--set", train_options.overrides, "Override one setting: section.key=value (repeatable)");
  CLI::Option* train_stage = train->add_option(
      "--stage", train_options.stage,
      "One stage: pursuit-straight, pursuit-circle, pursuit-random, pursuit-mixed, pursuit-matrix, bait-..., "
      "multi-pursuit, multi-bait; or multi (every multi-UAV turn); default: the whole 1v1 schedule");
  train->add_option("--out", train_options.out, "Output directory (one subdirectory per stage for the whole schedule)")
      ->capture_default_str();
  CLI::Option* train_init =
      train->add_option("--init", train_options.init, "Start from this model file instead of random weights");
  CLI::Option* train_pursuit = train
                                   ->add_option("--pursuit", train_options.pursuit,
                                                "Multi-UAV stages: the pursuit model to start from / fly frozen")
                                   ->capture_default_str();
  CLI::Option* train_bait =
      train->add_option("--bait", train_options.bait,
                        std::string("Multi-UAV stages: the bait model to start from / fly frozen (default ") +
                            wingman::cli::kDefaultBaitModel + "; not needed with schedule.multi_no_roles)");
  train
      ->add_option("--recipe", train_options.recipe,
                   "Every stage from random weights to the shipped team, one folder each under --out, then the choice "
                   "between candidates on validation seeds (docs/recipe.md): team")
      ->excludes(train_stage)
      ->excludes(train_init)
      ->excludes(train_pursuit)
      ->excludes(train_bait);
  std::string train_seed;
  train->add_option("--seed", train_seed, "The training seed (learner.seed)")->transform(DecimalInteger());
  CLI::Option* train_resume = train->add_flag(
      "--resume", train_options.resume, "Continue a killed run from its checkpoint (completed stages are skipped)");
  train->add_flag("--force", train_options.force, force_help)->excludes(train_resume);

  wingman::cli::CompareOptions compare_options;
  CLI::App* compare = app.add_subcommand(
      "compare",
      "Train DQN, Double DQN, Double DQN + PER and MEADDQN + PER on one task; plot and tabulate (paper Fig. 9)");
  compare->add_option("--config", compare_options.config, "TOML settings file");
  compare->add_option("--set", compare_options.overrides, "Override one setting: section.key=value (repeatable)");
  compare->add_option("--stage", compare_options.stage, "The task, a stage name")->capture_default_str();
  compare->add_option("--steps", compare_options.steps, "Env steps per algorithm (default: the stage's budget)")
      ->transform(DecimalInteger());
  compare->add_option("--algorithms", compare_options.algorithms, "Comma-separated algorithms")
      ->delimiter(',')
      ->capture_default_str();
  compare->add_option("--init", compare_options.init, "Start every algorithm from this model file");
  compare->add_option("--out", compare_options.out, "Output directory")->capture_default_str();
  CLI::Option* compare_resume =
      compare->add_flag("--resume", compare_options.resume, "Reuse finished algorithms and resume an interrupted one");
  compare->add_flag("--force", compare_options.force, force_help)->excludes(compare_resume);
  compare->add_option("--seeds", compare_options.seeds, "Training seeds per algorithm (learner.seed, +1, ...)")
      ->transform(DecimalInteger())
      ->capture_default_str();
  compare
      ->add_option("--eval-episodes", compare_options.eval_episodes,
                   "Greedy episodes per snapshot on held-out seeds (0: no greedy curves)")
      ->transform(DecimalInteger())
      ->capture_default_str();
  compare->add_option("--eval-seed", compare_options.eval_seed, "The greedy episodes' first seed")
      ->transform(DecimalInteger())
      ->capture_default_str();
  compare->add_option("--snapshots", compare_options.snapshots, "Greedy points per run")
      ->transform(DecimalInteger())
      ->capture_default_str();
#endif

  std::string names;
  bool known = false;
  for (const CLI::App* sub : app.get_subcommands({})) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
    known = known || (argc > 1 && sub->get_name() == argv[1]);
  }
  if (argc > 1 && argv[1][0] != '-' && !known) {
    std::fprintf(stderr, "wingman: error: unknown command '%s': expected one of %s (see wingman --help)\n", argv[1],
                 names.c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "wingman: error: %s (see wingman --help)\n", e.what());
    return e.get_exit_code() == 0 ? 2 : e.get_exit_code();
  }

  bool distributable = eval->parsed() || ladder->parsed();
#ifdef WINGMAN_WITH_TORCH
  distributable = distributable || train->parsed();
#endif
  if (world->size() > 1 && !distributable) {
    if (!world->root()) return 2;  // rank 0 says it
    std::fprintf(
        stderr, "wingman: error: only train, eval and ladder run as an MPI job of %d ranks (start %s without mpirun)\n",
        world->size(), argv[1]);
    return 2;
  }
  eval_options.comm = world;
  ladder_options.comm = world;
  ladder_options.command_line = command_line;
  eval_options.command_line = command_line;
  sim_options.command_line = command_line;
  if (simulate->parsed())
    return wingman::cli::ReportErrors("simulate", [&] { return wingman::cli::Simulate(sim_options); });
  if (model_info->parsed()) {
    return wingman::cli::ReportErrors("model info", [&] {
      std::fputs(wingman::rl::DescribeModel(model_file).c_str(), stdout);
      return 0;
    });
  }
  if (config->parsed()) {
    return wingman::cli::ReportErrors("config", [&] {
      std::fputs(wingman::config::ToToml(wingman::cli::ResolveSettings(config_file, config_overrides)).c_str(), stdout);
      return 0;
    });
  }
#ifdef WINGMAN_WITH_TORCH
  train_options.comm = world;
  if (!train_seed.empty()) train_options.overrides.push_back("learner.seed=" + train_seed);
  if (!init_seed.empty()) init_options.overrides.push_back("learner.seed=" + init_seed);
  train_options.command_line = command_line;
  compare_options.command_line = command_line;
  if (model_init->parsed())
    return wingman::cli::ReportErrors("model init", [&] { return wingman::cli::InitModel(init_options); });
  if (train->parsed())
    return wingman::cli::ReportErrors(
        "train", [&] { return wingman::cli::Train(train_options); }, *world);
  if (compare->parsed())
    return wingman::cli::ReportErrors("compare", [&] { return wingman::cli::Compare(compare_options); });
#endif
  if (eval->parsed())
    return wingman::cli::ReportErrors(
        "eval", [&] { return wingman::cli::Eval(eval_options); }, *world);
  if (ladder->parsed())
    return wingman::cli::ReportErrors(
        "ladder", [&] { return wingman::cli::Ladder(ladder_options); }, *world);
  return 2;
}
