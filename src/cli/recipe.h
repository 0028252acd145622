// `wingman train --recipe team`: every stage from random weights to the shipped
// team in one resumable run (docs/recipe.md). Each step trains one stage into its
// own folder under the run's, starting from an earlier step's model; the teacher
// turn's late models are then flown pure on validation seeds and the best becomes
// DIR/team.pt, which DIR/summary.json names as the red team.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cli/train.h"
#include "config/config.h"
#include "rl/trainer.h"

namespace wingman::cli {

/// The recipes `--recipe` knows.
inline constexpr const char* kTeamRecipe = "team";

/// One step of a recipe: a stage trained into DIR/folder.
struct RecipeStep {
  std::string folder;  // "03-pursuit-random"
  rl::StageSpec stage;
  std::vector<std::string> overrides;  // applied to the recipe's settings, as --set is
  int init_from = -1;                  // the step whose model it starts from (-1: random weights)
  int partner_from = -1;               // a turn with roles: the step whose model flies the other role
};

/// A model the recipe makes for the main job and the docs: models/NAME.pt.
struct RecipeProduct {
  std::string name;
  int step = -1;
};

struct Recipe {
  std::vector<RecipeStep> steps;
  std::vector<RecipeProduct> products;  // besides "team", the choice
  int teacher_step = -1;                // its snapshots and model are the candidates
  int before_teacher_step = -1;         // the pursuer before the teacher: a candidate too
};

/// The team recipe for these settings: the 1v1 curriculum of each role (its
/// matrix stage recipe.matrix_turns times), the multi-UAV rounds with the paper's
/// roles, then the teacher turn (pursuit without roles behind the training shield,
/// annealed away over recipe.teacher_anneal_fraction of recipe.teacher_steps).
Recipe TeamRecipe(const config::Settings& settings);

/// The settings a step trains under: `recipe` with the step's overrides, validated.
config::Settings StepSettings(const config::Settings& recipe, const RecipeStep& step);

/// Runs (or with options.resume continues) options.recipe into options.out. Returns
/// 0 when done, InterruptedExitCode() when interrupted (the running step's
/// checkpoint saved).
int RunRecipe(const TrainOptions& options);

}  // namespace wingman::cli
