// `wingman train --recipe team` (cli/recipe.h): the plan of steps and how they
// chain, then a tiny recipe end to end: its summary and team, a finished run
// resumed, an interrupted one resumed, and the bad inputs that must lose nothing.
#include "cli/recipe.h"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/cli_support.h"

namespace wingman::testing {
namespace {

namespace fs = std::filesystem;
using cli::Recipe;
using cli::RecipeStep;

int StepNamed(const Recipe& recipe, const std::string& stage) {
  for (std::size_t i = 0; i < recipe.steps.size(); ++i)
    if (recipe.steps[i].stage.name == stage) return static_cast<int>(i);
  return -1;
}

TEST(TeamRecipe, ChainsEveryStageFromRandomWeightsToTheTeacherTurn) {
  const Recipe recipe = cli::TeamRecipe(config::Settings{});
  // 5 + 1 stages a role (the matrix stage twice), a round of multi-UAV turns, the
  // teacher, then the 1v1 pursuer's imitation turn
  ASSERT_EQ(recipe.steps.size(), 16u);
  EXPECT_EQ(recipe.steps.front().folder, "01-pursuit-straight");
  EXPECT_EQ(recipe.steps[14].folder, "15-teacher");
  EXPECT_EQ(recipe.steps.back().folder, "16-pursuit-imitation");
  const int straight = StepNamed(recipe, "pursuit-straight"), matrix = StepNamed(recipe, "pursuit-matrix"),
            matrix2 = StepNamed(recipe, "pursuit-matrix-2"), bait_straight = StepNamed(recipe, "bait-straight"),
            bait_matrix2 = StepNamed(recipe, "bait-matrix-2"), multi_pursuit = StepNamed(recipe, "multi-pursuit-1"),
            multi_bait = StepNamed(recipe, "multi-bait-1"), teacher = StepNamed(recipe, "teacher"),
            imitation = StepNamed(recipe, "pursuit-imitation");
  for (int i : {straight, matrix, matrix2, bait_straight, bait_matrix2, multi_pursuit, multi_bait, teacher, imitation})
    ASSERT_GE(i, 0);
  EXPECT_EQ(recipe.steps[straight].init_from, -1);
  EXPECT_EQ(recipe.steps[bait_straight].init_from, -1);
  EXPECT_EQ(recipe.steps[matrix2].init_from, matrix);
  EXPECT_EQ(recipe.steps[matrix2].stage.opponent, rl::Opponent::kMatrix);
  EXPECT_EQ(recipe.steps[imitation].init_from, matrix2);
  EXPECT_EQ(recipe.steps[imitation].stage.opponent, rl::Opponent::kMatrix);
  EXPECT_EQ(recipe.steps[imitation].stage.env_steps, config::RecipeConfig{}.imitation_steps);
  EXPECT_EQ(recipe.steps[multi_pursuit].init_from, matrix2);  // the team's steps do not start from it
  EXPECT_EQ(recipe.steps[multi_pursuit].partner_from, bait_matrix2);
  EXPECT_EQ(recipe.steps[multi_bait].init_from, bait_matrix2);
  EXPECT_EQ(recipe.steps[multi_bait].partner_from, multi_pursuit);
  EXPECT_EQ(recipe.steps[teacher].init_from, multi_pursuit);
  EXPECT_EQ(recipe.steps[teacher].partner_from, -1);
  EXPECT_EQ(recipe.steps[teacher].stage.env_steps, config::RecipeConfig{}.teacher_steps);
  EXPECT_EQ(recipe.teacher_step, teacher);
  EXPECT_EQ(recipe.before_teacher_step, multi_pursuit);
  // each step starts from an earlier one
  for (std::size_t i = 0; i < recipe.steps.size(); ++i) {
    EXPECT_LT(recipe.steps[i].init_from, static_cast<int>(i));
    EXPECT_LT(recipe.steps[i].partner_from, static_cast<int>(i));
  }
  std::string products;
  for (const cli::RecipeProduct& p : recipe.products) products += p.name + "=" + recipe.steps[p.step].stage.name + " ";
  EXPECT_EQ(products,
            "pursuit-basic=pursuit-mixed pursuit=pursuit-imitation bait=bait-matrix-2 "
            "team-pursuit=multi-pursuit-1 team-bait=multi-bait-1 ");
}

TEST(TeamRecipe, FollowsTheSchedulesBudgetsAndRounds) {
  config::Settings settings;
  settings.schedule.recipe.matrix_turns = 1;
  settings.schedule.multi_rounds = 2;
  settings.schedule.matrix_steps = 1234;
  const Recipe recipe = cli::TeamRecipe(settings);
  ASSERT_EQ(recipe.steps.size(), 10u + 1u + 4u + 1u);
  EXPECT_EQ(StepNamed(recipe, "pursuit-matrix-2"), -1);
  EXPECT_EQ(recipe.steps[StepNamed(recipe, "pursuit-matrix")].stage.env_steps, 1234);
  EXPECT_EQ(recipe.before_teacher_step, StepNamed(recipe, "multi-pursuit-2"));
  EXPECT_EQ(recipe.steps[StepNamed(recipe, "multi-pursuit-2")].init_from, StepNamed(recipe, "multi-pursuit-1"));
  EXPECT_EQ(recipe.steps[StepNamed(recipe, "multi-pursuit-2")].partner_from, StepNamed(recipe, "multi-bait-1"));
  // no imitation turn: the matrix stage's pursuer is the product
  settings.schedule.recipe.imitation_steps = 0;
  const Recipe plain = cli::TeamRecipe(settings);
  ASSERT_EQ(plain.steps.size(), 10u + 4u + 1u);
  EXPECT_EQ(StepNamed(plain, "pursuit-imitation"), -1);
  std::string products;
  for (const cli::RecipeProduct& p : plain.products) products += p.name + "=" + plain.steps[p.step].stage.name + " ";
  EXPECT_EQ(products.substr(0, 45), "pursuit-basic=pursuit-mixed pursuit=pursuit-m");
}

TEST(TeamRecipe, TheShieldFliesInTheImitationAndTeacherTurnsOnlyWhateverTheSettingsSay) {
  config::Settings settings;
  settings.schedule.shield = true;
  settings.schedule.multi_roles = config::MultiRoles::kNone;
  settings.schedule.recipe.teacher_anneal_fraction = 0.25;
  settings.schedule.recipe.teacher_steps = 5000;
  settings.schedule.recipe.candidate_every_steps = 700;
  const Recipe recipe = cli::TeamRecipe(settings);
  for (const RecipeStep& step : recipe.steps) {
    const config::Settings s = cli::StepSettings(settings, step);
    const bool teacher = step.stage.name == "teacher", imitation = step.stage.name == "pursuit-imitation";
    EXPECT_EQ(s.schedule.shield, teacher || imitation) << step.folder;
    EXPECT_EQ(s.learner.loss, imitation ? config::Loss::kImitation : config::Loss::kTd) << step.folder;
    if (imitation) {
      EXPECT_TRUE(s.schedule.teacher.shadow);
      EXPECT_DOUBLE_EQ(s.schedule.teacher.anneal_fraction, config::RecipeConfig{}.imitation_anneal_fraction);
    }
    if (!step.stage.scenarios.empty()) {
      EXPECT_EQ(s.schedule.multi_roles, teacher ? config::MultiRoles::kNone : config::MultiRoles::kFixed)
          << step.folder;
    }
    // the teacher turn alone observes the proximity inputs and pays the crowding cost
    EXPECT_EQ(s.learner.observation, teacher ? sim::ObservationPreset::kProximity : sim::ObservationPreset::kPaper)
        << step.folder;
    EXPECT_DOUBLE_EQ(s.model.pursuit.teammate_clearance_m, teacher ? 300.0 : 0.0) << step.folder;
    if (!teacher) continue;
    EXPECT_DOUBLE_EQ(s.model.pursuit.teammate_penalty, 3.0);
    EXPECT_DOUBLE_EQ(s.model.pursuit.teammate_horizon_s, 3.0);
    EXPECT_DOUBLE_EQ(s.schedule.teacher.anneal_fraction, 0.25);
    EXPECT_EQ(s.schedule.multi_steps, 5000);
    EXPECT_EQ(s.schedule.snapshot_every_steps, 700);
  }
}

// A recipe of a few seconds: every stage 1500 env steps, a small teacher turn.
std::string TinyRecipe(const fs::path& out, int teacher_steps = 2000) {
  return "train --recipe team --config " + std::string(WINGMAN_SOURCE_DIR) +
         "/configs/quick.toml --set schedule.basic_straight_steps=1500 --set schedule.basic_circle_steps=1500 "
         "--set schedule.basic_random_steps=1500 --set schedule.basic_mixed_steps=1500 --set "
         "schedule.matrix_steps=1500 "
         "--set schedule.multi_steps=1500 --set recipe.imitation_steps=1500 --set recipe.teacher_steps=" +
         std::to_string(teacher_steps) +
         " --set recipe.candidate_every_steps=500 --set recipe.validation_episodes=2 "
         "--set recipe.validation_time_limit_s=30 --set learner.learning_starts=500 "
         "--set schedule.episode_time_limit_s=60 --seed 3 --out " +
         out.string();
}

TEST(TeamRecipeRun, EndsWithTheChosenTeamItsSpecAndTheProvenanceOfEveryModel) {
  const fs::path out = TempDir("recipe_run");
  const Result run = RunWingman(TinyRecipe(out));
  ASSERT_EQ(run.code, 0) << run.output;
  const nlohmann::json summary = nlohmann::json::parse(Slurp(out / "summary.json"));
  EXPECT_EQ(summary.at("red"), "team:" + (out / "team.pt").string() + "+shield");
  EXPECT_EQ(summary.at("seed"), 3);
  EXPECT_EQ(summary.at("steps").size(), 16u);
  // team.pt is the chosen candidate's bytes, and that candidate was flown
  const std::string chosen = summary.at("chosen").at("file");
  EXPECT_EQ(Slurp(out / "team.pt"), Slurp(chosen));
  const nlohmann::json choice = nlohmann::json::parse(Slurp(out / "choice.json"));
  ASSERT_GE(choice.at("candidates").size(), 3u);  // the pursuer before the teacher, a snapshot, the last model
  bool found = false;
  for (const nlohmann::json& c : choice.at("candidates")) {
    found = found || c.at("file") == chosen;
    EXPECT_EQ(c.at("rows").size(), 3u);                                                         // 2v1, 2v2, 3v2
    EXPECT_GE(c.at("lose").get<int>(), summary.at("chosen").at("validation_lose").get<int>());  // the fewest
  }
  EXPECT_TRUE(found);
  for (const auto& [name, file] : summary.at("models").items()) {
    const Result info = RunWingman("model info " + file.get<std::string>());
    EXPECT_EQ(info.code, 0) << name << ": " << info.output;
    EXPECT_NE(info.output.find("seed 3"), std::string::npos) << name << ": " << info.output;
    EXPECT_EQ(info.output.find("no provenance"), std::string::npos) << name << ": " << info.output;
  }
  // the team flies as the summary says
  const Result flown = RunWingman("eval --scenarios 2v1 --time-limits 10 --episodes 1 --blue matrix --red " +
                                  summary.at("red").get<std::string>() + " --out " + (out.string() + "-eval"));
  EXPECT_EQ(flown.code, 0) << flown.output;

  // resumed when finished: every step is skipped and the same team chosen again
  const Result again = RunWingman(TinyRecipe(out) + " --resume");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("recipe: 16 of 16 steps finished earlier, skipped"), std::string::npos) << again.output;
  EXPECT_EQ(again.output.find("env steps, writing to"), std::string::npos) << again.output;
  EXPECT_EQ(Slurp(out / "team.pt"), Slurp(chosen));
}

TEST(TeamRecipeRun, BadInputIsOneLineAndLosesNothing) {
  const fs::path out = TempDir("recipe_bad");
  ASSERT_EQ(RunWingman(TinyRecipe(out)).code, 0);
  const std::string state = Slurp(out / "recipe.json"), team = Slurp(out / "team.pt");

  // other settings (the learning rate: every step's)
  const Result other = RunWingman(TinyRecipe(out) + " --set learner.learning_rate=0.001 --resume");
  EXPECT_EQ(other.code, 2) << other.output;
  EXPECT_EQ(CountLines(other.output), 1) << other.output;
  EXPECT_NE(other.output.find(out.string() + "/01-pursuit-straight: trained under other settings"), std::string::npos)
      << other.output;
  EXPECT_EQ(Slurp(out / "recipe.json"), state);

  // a corrupt intermediate model
  const fs::path model = out / "05-pursuit-matrix" / "model.pt";
  const std::string bytes = Slurp(model);
  { std::ofstream(model, std::ios::app) << "x"; }
  const Result corrupt = RunWingman(TinyRecipe(out) + " --resume");
  EXPECT_EQ(corrupt.code, 1) << corrupt.output;
  EXPECT_EQ(CountLines(corrupt.output), 1) << corrupt.output;
  EXPECT_NE(corrupt.output.find(model.string() + ": changed since the recipe wrote it"), std::string::npos)
      << corrupt.output;
  EXPECT_EQ(Slurp(out / "team.pt"), team);

  // a missing one
  fs::remove(model);
  const Result missing = RunWingman(TinyRecipe(out) + " --resume");
  EXPECT_EQ(missing.code, 1) << missing.output;
  EXPECT_NE(missing.output.find(model.string() + ": missing, but the recipe finished this step"), std::string::npos)
      << missing.output;
  EXPECT_EQ(Slurp(out / "recipe.json"), state);
  { std::ofstream(model, std::ios::binary) << bytes; }
  EXPECT_EQ(RunWingman(TinyRecipe(out) + " --resume").code, 0);

  // a recipe run again into its folder without --resume or --force
  const Result again = RunWingman(TinyRecipe(out));
  EXPECT_EQ(again.code, 2) << again.output;
  EXPECT_EQ(Slurp(out / "team.pt"), team);

  const Result unknown = RunWingman("train --recipe teams --out " + (out.string() + "-unknown"));
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.output.find("--recipe teams: unknown recipe (expected team)"), std::string::npos) << unknown.output;
  const Result mixed = RunWingman("train --recipe team --stage multi --out " + (out.string() + "-mixed"));
  EXPECT_NE(mixed.code, 0);
  EXPECT_FALSE(fs::exists(out.string() + "-mixed"));
}

TEST(TeamRecipeRun, RetrainChangedTrainsAgainOnlyTheStepsOtherSettingsChange) {
  const fs::path out = TempDir("recipe_retrain");
  ASSERT_EQ(RunWingman(TinyRecipe(out)).code, 0);
  const std::string first = Slurp(out / "01-pursuit-straight" / "model.pt"),
                    imitation = Slurp(out / "16-pursuit-imitation" / "model.pt"),
                    teacher = Slurp(out / "15-teacher" / "model.pt");
  // the teacher turn's crowding cost changes that step alone: it trains again, its files moved aside
  const std::string changed = TinyRecipe(out) + " --set recipe.teacher_teammate_penalty=5 --resume";
  const Result refused = RunWingman(changed);
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_NE(refused.output.find("15-teacher: trained under other settings"), std::string::npos) << refused.output;
  const Result retrained = RunWingman(changed + " --retrain-changed");
  ASSERT_EQ(retrained.code, 0) << retrained.output;
  EXPECT_NE(retrained.output.find("15 of 16 steps finished earlier, skipped"), std::string::npos) << retrained.output;
  EXPECT_EQ(Slurp(out / "01-pursuit-straight" / "model.pt"), first);
  EXPECT_EQ(Slurp(out / "16-pursuit-imitation" / "model.pt"), imitation);
  EXPECT_NE(Slurp(out / "15-teacher" / "model.pt"), teacher);
  int aside = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(out)) {
    if (e.path().filename().string().rfind("15-teacher.old-", 0) != 0) continue;
    ++aside;
    EXPECT_EQ(Slurp(e.path() / "model.pt"), teacher);  // nothing lost
  }
  EXPECT_EQ(aside, 1);
  // now trained under these settings: a plain resume accepts them
  EXPECT_EQ(RunWingman(changed).code, 0);
  // the imitation turn's budget changes step 16 alone
  const std::string new_teacher = Slurp(out / "15-teacher" / "model.pt");
  const Result shorter = RunWingman(changed + " --set recipe.imitation_steps=1200 --retrain-changed");
  ASSERT_EQ(shorter.code, 0) << shorter.output;
  EXPECT_NE(shorter.output.find("16-pursuit-imitation: trained under other settings"), std::string::npos)
      << shorter.output;
  EXPECT_EQ(Slurp(out / "15-teacher" / "model.pt"), new_teacher);
  EXPECT_NE(Slurp(out / "16-pursuit-imitation" / "model.pt"), imitation);
  // the flag retrains a recipe on resume only
  const Result alone = RunWingman(TinyRecipe(out) + " --retrain-changed");
  EXPECT_EQ(alone.code, 2) << alone.output;
  const Result no_recipe =
      RunWingman("train --stage pursuit-straight --resume --retrain-changed --out " + (out.string() + "-stage"));
  EXPECT_EQ(no_recipe.code, 2) << no_recipe.output;
  EXPECT_EQ(CountLines(no_recipe.output), 1) << no_recipe.output;
  EXPECT_NE(no_recipe.output.find("--retrain-changed: retrains a recipe's steps"), std::string::npos)
      << no_recipe.output;
}

TEST(TeamRecipeRun, AnInterruptedRecipeResumesWhereItStopped) {
  const fs::path out = TempDir("recipe_interrupted");
  // stopped in its teacher turn (SIGTERM: the running step saves its checkpoint)
  const Result stopped = RunWingmanStoppedAt(TinyRecipe(out, 6000), "teacher: step 15/16", out.string() + ".log");
  ASSERT_EQ(stopped.code, 128 + SIGTERM) << stopped.output;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  const Result resumed = RunWingman(TinyRecipe(out, 6000) + " --resume");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("steps finished earlier, skipped"), std::string::npos) << resumed.output;
  const nlohmann::json summary = nlohmann::json::parse(Slurp(out / "summary.json"));
  EXPECT_EQ(summary.at("steps").size(), 16u);
  for (const nlohmann::json& step : summary.at("steps"))
    EXPECT_TRUE(fs::exists(out / step.at("folder").get<std::string>() / "model.pt"));
}

}  // namespace
}  // namespace wingman::testing
