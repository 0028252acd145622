#include "cli/model_command.h"

#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/errors.h"
#include "cli/number_options.h"
#include "rl/provenance.h"
#ifdef WINGMAN_WITH_TORCH
#include "cli/train.h"
#endif

namespace wingman::cli {

Command DeclareModelCommand(CLI::App& app, const CommandContext&) {
  CLI::App* model = app.add_subcommand("model", "Inspect a model file");
  model->require_subcommand(1);
  auto file = std::make_shared<std::filesystem::path>();
  CLI::App* info = model->add_subcommand("info",
                                         "Print a model's sizes and provenance: each stage of its chain from random "
                                         "weights (commit, seed, settings digest, steps, wall time, parent)");
  info->add_option("file", *file, "The model file")->required();
  // `model init` needs LibTorch (the network's initialisation): a build without it has none
  CLI::App* init_app = nullptr;
  std::function<int()> run_init;
#ifdef WINGMAN_WITH_TORCH
  auto init = std::make_shared<InitModelOptions>();
  auto seed = std::make_shared<std::string>();
  init_app = model->add_subcommand(
      "init",
      "Write a network with the settings' seeded random weights and no training (an ablation: what training adds)");
  init_app->add_option("--config", init->config,
                       "TOML settings file (learner.hidden, learner.observation, learner.seed)");
  init_app->add_option("--set", init->overrides, "Override one setting: section.key=value (repeatable)");
  init_app->add_option("--role", init->role, "pursuit or bait")->capture_default_str();
  init_app->add_option("--out", init->out, "The model file to write")->required();
  init_app->add_flag("--force", init->force, "Replace the file if it exists");
  init_app->add_option("--seed", *seed, "The seed of the weights (learner.seed)")->transform(DecimalInteger());
  run_init = [init, seed] {
    if (!seed->empty()) init->overrides.push_back("learner.seed=" + *seed);
    return ReportErrors("model init", [&] { return InitModel(*init); });
  };
#endif
  return {model, false, [file, init_app, run_init] {
            if (init_app != nullptr && init_app->parsed()) return run_init();
            return ReportErrors("model info", [&] {
              std::fputs(rl::DescribeModel(*file).c_str(), stdout);
              return 0;
            });
          }};
}

}  // namespace wingman::cli
