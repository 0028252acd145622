#include "cli/recipe.h"

#include <algorithm>
#include <map>
#include <optional>
#include <utility>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "cli/errors.h"
#include "cli/eval.h"
#include "cli/output_folder.h"
#include "cli/simulate.h"
#include "io/atomic_file.h"
#include "io/run_folder.h"
#include "rl/model_file.h"
#include "rl/provenance.h"
#include "rl/shield_teacher.h"
#include "rl/stage_files.h"
#include "sim/observation.h"

namespace wingman::cli {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

Recipe TeamRecipe(const config::Settings& settings) {
  const config::ScheduleConfig& sc = settings.schedule;
  const config::RecipeConfig& rc = sc.recipe;
  Recipe recipe;
  auto add = [&](rl::StageSpec stage, int init_from, int partner_from, std::vector<std::string> overrides) {
    const int index = static_cast<int>(recipe.steps.size());
    std::string folder = fmt::format("{:02d}-{}", index + 1, stage.name);
    recipe.steps.push_back({std::move(folder), std::move(stage), std::move(overrides), init_from, partner_from});
    return index;
  };
  // the recipe decides where the shield and the roles fly, whatever the settings say
  const std::vector<std::string> unshielded = {"schedule.shield=false"};
  const std::vector<std::string> with_roles = {"schedule.shield=false", "schedule.multi_roles=fixed"};
  int last[2] = {-1, -1};  // each role's latest step

  // the paper's 1v1 curriculum, each role from random weights
  for (const rl::StageSpec& stage : rl::OneVsOneSchedule(sc)) {
    const int role = static_cast<int>(stage.role);
    const bool matrix = stage.opponent == rl::Opponent::kMatrix;
    const std::int64_t turns = matrix ? rc.matrix_turns : 1;
    for (std::int64_t turn = 1; turn <= turns; ++turn) {
      rl::StageSpec step = stage;
      if (turn > 1) step.name += fmt::format("-{}", turn);
      last[role] = add(step, last[role], -1, unshielded);
    }
    if (stage.role == rl::Role::kPursuit && stage.opponent == rl::Opponent::kMixed)
      recipe.products.push_back({"pursuit-basic", last[role]});
  }
  const int duel_pursuer = last[0];  // the imitation turn's start
  recipe.products.push_back({"bait", last[1]});

  // the multi-UAV rounds with the paper's roles, each role's turn beside the other's latest model
  config::ScheduleConfig roles = sc;
  roles.multi_roles = config::MultiRoles::kFixed;
  for (const rl::StageSpec& turn : rl::MultiSchedule(roles)) {
    const int role = static_cast<int>(turn.role);
    last[role] = add(turn, last[role], last[1 - role], with_roles);
  }
  recipe.products.push_back({"team-pursuit", last[0]});
  recipe.products.push_back({"team-bait", last[1]});
  recipe.before_teacher_step = last[0];

  // the teacher turn: no roles, behind the training shield, which leaves
  config::ScheduleConfig teacher_schedule = sc;
  teacher_schedule.multi_steps = rc.teacher_steps;
  rl::StageSpec teacher = rl::FindStage("multi-pursuit", teacher_schedule);
  teacher.name = "teacher";
  recipe.teacher_step = add(
      teacher, last[0], -1,
      {"schedule.shield=true", "schedule.multi_roles=none", fmt::format("schedule.multi_steps={}", rc.teacher_steps),
       fmt::format("teacher.anneal_fraction={}", rc.teacher_anneal_fraction),
       fmt::format("schedule.snapshot_every_steps={}", rc.candidate_every_steps),
       fmt::format("learner.observation={}", sim::ObservationPresetName(rc.teacher_observation)),
       fmt::format("reward.pursuit.teammate_clearance_m={}", rc.teacher_teammate_clearance_m),
       fmt::format("reward.pursuit.teammate_penalty={}", rc.teacher_teammate_penalty),
       fmt::format("reward.pursuit.teammate_horizon_s={}", rc.teacher_teammate_horizon_s)});

  // the 1v1 pursuer's imitation turn, the duel's shield as the expert: a branch
  // from the duel's last pursuer that the team's steps do not start from (flown
  // as the team, it loses more: docs/experiments/shield-teacher.md), last so
  // that the other steps keep their folders
  int pursuer = duel_pursuer;
  if (rc.imitation_steps > 0) {
    config::ScheduleConfig imitation_schedule = sc;
    imitation_schedule.matrix_steps = rc.imitation_steps;
    rl::StageSpec imitation = rl::FindStage("pursuit-matrix", imitation_schedule);
    imitation.name = "pursuit-imitation";
    pursuer = add(imitation, duel_pursuer, -1,
                  {"schedule.shield=true", "learner.loss=imitation", "teacher.shadow=true",
                   fmt::format("schedule.matrix_steps={}", rc.imitation_steps),
                   fmt::format("teacher.anneal_fraction={}", rc.imitation_anneal_fraction)});
  }
  recipe.products.insert(recipe.products.begin() + 1, {"pursuit", pursuer});
  return recipe;
}

config::Settings StepSettings(const config::Settings& recipe, const RecipeStep& step) {
  config::Settings settings = recipe;
  for (const std::string& assignment : step.overrides) config::ApplyOverride(settings, assignment);
  config::Validate(settings, step.folder);
  return settings;
}

namespace {

std::string FileDigest(const fs::path& file) { return rl::Digest(rl::ReadModelFile(file)); }

ordered_json ReadJson(const fs::path& file) {
  try {
    return ordered_json::parse(io::ReadFile(file));
  } catch (const nlohmann::json::exception& e) {
    throw rl::ModelError(fmt::format("{}: not valid JSON ({})", file.string(), e.what()));
  }
}

// What a step was trained under, as a digest: its settings without the [recipe]
// section, which reaches a step only through the overrides the recipe gives it (so
// changing the teacher turn's keys changes the teacher turn alone).
std::string StepDigest(config::Settings settings) {
  settings.schedule.recipe = config::RecipeConfig{};
  return rl::Digest(config::ToToml(settings));
}

// The step digest of settings written as TOML, as this build reads them (keys added
// since, at their defaults; comments ignored): what a resumed recipe compares.
std::string SettingsDigestOf(const std::string& toml) {
  config::Settings settings;
  config::ApplyToml(settings, toml, "recipe.json's settings");
  return StepDigest(settings);
}

// DIR/recipe.json: the recipe, and each finished step's model digest and settings,
// so that a resumed run continues from the files it wrote, trained as it would train them.
class RecipeState {
 public:
  RecipeState(fs::path out, const std::string& recipe_name, bool resume, bool root)
      : file_(std::move(out) / "recipe.json"), root_(root) {
    if (resume && fs::exists(file_)) {
      state_ = ReadJson(file_);
      try {
        const std::string written = state_.at("recipe").get<std::string>();
        if (written != recipe_name)
          throw UsageError(
              fmt::format("{}: the recipe '{}' runs here, not '{}'", file_.string(), written, recipe_name));
        for (const auto& [folder, step] : state_.at("steps").items()) {
          step.at("model").get<std::string>();
          step.at("settings_toml").get<std::string>();
        }
      } catch (const nlohmann::json::exception& e) {
        throw rl::ModelError(fmt::format("{}: not a Wingman recipe state ({})", file_.string(), e.what()));
      }
      return;
    }
    state_ = {{"recipe", recipe_name}, {"steps", ordered_json::object()}};
    Write();
  }

  bool Finished(const std::string& folder) const { return state_.at("steps").contains(folder); }

  /// A finished step's model is the file the recipe wrote, and was trained under
  /// the settings this run would train it under; throws naming what differs.
  void CheckFinished(const fs::path& dir, const std::string& folder, const config::Settings& settings) const {
    const ordered_json& step = state_.at("steps").at(folder);
    const fs::path model = dir / "model.pt";
    if (!fs::exists(model)) {
      throw rl::ModelError(
          fmt::format("{}: missing, but the recipe finished this step (recipe.json) and its later "
                      "steps start from it: restore it, or start over with --force",
                      model.string()));
    }
    const std::string digest = FileDigest(model), recorded = step.at("model").get<std::string>();
    if (digest != recorded) {
      throw rl::ModelError(
          fmt::format("{}: changed since the recipe wrote it (digest {}, recorded {}): restore it, or "
                      "start over with --force",
                      model.string(), digest, recorded));
    }
    if (!TrainedUnder(dir, folder, settings)) {
      throw UsageError(
          fmt::format("{}: trained under other settings (digest {}, now {}): resume with the same --config, "
                      "--set and --seed, retrain what they change with --retrain-changed, or start over with --force",
                      dir.string(), RecordedDigest(dir, folder), StepDigest(settings)));
    }
  }

  /// Whether the finished step was trained under `settings` (as this build reads them).
  bool TrainedUnder(const fs::path& dir, const std::string& folder, const config::Settings& settings) const {
    return RecordedDigest(dir, folder) == StepDigest(settings);
  }

  /// Forgets a finished step (it trains again).
  void Forget(const std::string& folder) {
    state_.at("steps").erase(folder);
    Write();
  }

  void Finish(const std::string& folder, const std::string& model_digest, const config::Settings& settings) {
    state_["steps"][folder] = {{"model", model_digest}, {"settings_toml", config::ToToml(settings)}};
    Write();
  }

 private:
  fs::path file_;
  bool root_;
  ordered_json state_;

  void Write() const {
    if (root_) io::WriteFileAtomically(file_, state_.dump(2) + "\n");
  }

  std::string RecordedDigest(const fs::path& dir, const std::string& folder) const {
    try {
      return SettingsDigestOf(state_.at("steps").at(folder).at("settings_toml").get<std::string>());
    } catch (const config::ConfigError& e) {
      throw UsageError(
          fmt::format("{}: its settings do not read here ({}); start over with --force", dir.string(), e.what()));
    }
  }
};

// One candidate team and how it flew pure on the validation seeds.
struct Candidate {
  fs::path file;
  std::string digest;
  std::int64_t env_steps = 0;  // into the teacher turn (-1: the pursuer before it)
  int win = 0, standoff = 0, lose = 0;
  ordered_json rows = ordered_json::array();
};

// The teacher turn's models once the shield has left, and the pursuer before it.
std::vector<Candidate> Candidates(const fs::path& out, const Recipe& recipe, const config::Settings& teacher_settings) {
  std::vector<Candidate> candidates;
  candidates.push_back({out / recipe.steps[recipe.before_teacher_step].folder / "model.pt", "", -1});
  const RecipeStep& teacher = recipe.steps[recipe.teacher_step];
  const fs::path dir = out / teacher.folder;
  const double alone_from =
      teacher_settings.schedule.teacher.anneal_fraction * static_cast<double>(teacher.stage.env_steps);
  if (fs::exists(dir / "snapshots.csv")) {
    for (const rl::SnapshotRow& row : rl::ReadSnapshots(dir / "snapshots.csv"))
      if (static_cast<double>(row.env_steps) >= alone_from && row.env_steps < teacher.stage.env_steps)
        candidates.push_back({row.file, "", row.env_steps});
  }
  candidates.push_back({dir / "model.pt", "", teacher.stage.env_steps});
  for (Candidate& c : candidates) c.digest = FileDigest(c.file);
  return candidates;
}

// Each candidate flown pure (`team`) against the matrix game on the
// validation seeds; the rows of a candidate already flown (DIR/choice.json, by
// digest) are reused.
void FlyCandidates(const fs::path& out, const config::Settings& settings, std::vector<Candidate>& candidates,
                   dist::Communicator* comm) {
  const config::RecipeConfig& rc = settings.schedule.recipe;
  const bool root = comm == nullptr || comm->root();
  ordered_json written = {{"scenarios", sim::ScenarioListName(settings.schedule.multi_scenarios)},
                          {"validation_seed", rc.validation_seed},
                          {"episodes", rc.validation_episodes},
                          {"time_limit_s", rc.validation_time_limit_s},
                          {"candidates", ordered_json::array()}};
  const fs::path cache_file = out / "choice.json";
  std::map<std::string, ordered_json> cache;  // by the candidate's digest, when flown the same way
  if (fs::exists(cache_file)) {
    ordered_json cached = ReadJson(cache_file);
    ordered_json flown = cached.value("candidates", ordered_json::array());
    cached["candidates"] = ordered_json::array();
    if (cached == written)
      for (const ordered_json& c : flown) cache[c.value("digest", "")] = c.at("rows");
  }
  for (Candidate& c : candidates) {
    if (cache.count(c.digest) > 0) {
      c.rows = cache.at(c.digest);
    } else {
      EvalOptions e;
      e.scenarios.clear();
      for (const sim::Scenario& s : settings.schedule.multi_scenarios) e.scenarios.push_back(s.Name());
      e.red = "team:" + c.file.string();
      e.blue = "matrix";
      e.time_limits_s = {rc.validation_time_limit_s};
      e.episodes = static_cast<int>(rc.validation_episodes);
      e.seed = static_cast<std::uint64_t>(rc.validation_seed);
      e.progress = false;
      e.comm = comm;
      for (const EvalRow& row : Evaluate(e, settings))
        c.rows.push_back(
            {{"scenario", row.scenario}, {"win", row.win}, {"standoff", row.standoff}, {"lose", row.lose}});
    }
    for (const ordered_json& row : c.rows) {
      c.win += row.at("win").get<int>();
      c.standoff += row.at("standoff").get<int>();
      c.lose += row.at("lose").get<int>();
    }
    if (!root) continue;  // (the other ranks played their share of the episodes; rank 0 holds the rows)
    spdlog::info("recipe: candidate {} flown pure on seeds {}+: {} won, {} standoffs, {} lost", c.file.string(),
                 rc.validation_seed, c.win, c.standoff, c.lose);
    written["candidates"].push_back({{"file", c.file.string()},
                                     {"digest", c.digest},
                                     {"env_steps", c.env_steps},
                                     {"win", c.win},
                                     {"standoff", c.standoff},
                                     {"lose", c.lose},
                                     {"rows", c.rows}});
    io::WriteFileAtomically(cache_file, written.dump(2) + "\n");
  }
}

// The fewest losses, then the most wins, then the later model.
const Candidate& Choose(const std::vector<Candidate>& candidates) {
  const Candidate* best = &candidates.front();
  for (const Candidate& c : candidates)
    if (std::make_pair(-c.lose, c.win) >= std::make_pair(-best->lose, best->win)) best = &c;
  return *best;
}

double StepWallSeconds(const fs::path& dir) {
  const fs::path summary = dir / "summary.json";
  return fs::exists(summary) ? ReadJson(summary).value("wall_s", 0.0) : 0.0;
}

}  // namespace

int RunRecipe(const TrainOptions& o) {
  if (o.recipe != kTeamRecipe)
    throw UsageError(fmt::format("--recipe {}: unknown recipe (expected {})", o.recipe, kTeamRecipe));
  const config::Settings settings = ResolveSettings(o.config, o.overrides);
  const Recipe recipe = TeamRecipe(settings);
  // every step's settings are checked before anything is written
  std::vector<config::Settings> step_settings;
  for (const RecipeStep& step : recipe.steps) step_settings.push_back(StepSettings(settings, step));
  const bool root = o.comm == nullptr || o.comm->root();
  std::optional<io::RunFolder> folder;
  if (root) folder = ClaimOutputFolder(o.out, {"train", o.command_line, /*trains=*/true, o.resume, o.force});
  RecipeState state(o.out, o.recipe, o.resume, root);
  // the finished steps are checked before anything trains; with --retrain-changed, a
  // step trained under other settings, or after a step that trains again, trains again
  std::vector<bool> retrain(recipe.steps.size(), false);
  std::size_t finished = 0;
  for (std::size_t i = 0; i < recipe.steps.size(); ++i) {
    const RecipeStep& step = recipe.steps[i];
    if (!state.Finished(step.folder)) continue;
    const fs::path dir = o.out / step.folder;
    const auto retrained = [&](int from) { return from >= 0 && retrain[static_cast<std::size_t>(from)]; };
    if (o.retrain_changed && (retrained(step.init_from) || retrained(step.partner_from) ||
                              !state.TrainedUnder(dir, step.folder, step_settings[i]))) {
      retrain[i] = true;
      continue;
    }
    state.CheckFinished(dir, step.folder, step_settings[i]);
    ++finished;
  }
  if (finished > 0) spdlog::info("recipe: {} of {} steps finished earlier, skipped", finished, recipe.steps.size());
  for (std::size_t i = 0; i < recipe.steps.size(); ++i) {
    if (!retrain[i]) continue;
    const fs::path dir = o.out / recipe.steps[i].folder;
    state.Forget(recipe.steps[i].folder);  // every rank's state; the root's writes recipe.json
    if (root) {
      const fs::path aside = fs::exists(dir) ? io::MoveFolderAside(dir) : fs::path();
      spdlog::info("{}: trained under other settings or from a step that trains again: trains again{}",
                   recipe.steps[i].folder,
                   aside.empty() ? "" : fmt::format(" (its files moved to {})", aside.string()));
    }
  }
  if (o.comm != nullptr) o.comm->Barrier();
  InstallInterruptHandlers();

  for (std::size_t i = 0; i < recipe.steps.size(); ++i) {
    const RecipeStep& step = recipe.steps[i];
    const fs::path dir = o.out / step.folder;
    if (state.Finished(step.folder)) continue;
    rl::StageOptions options;
    options.out = dir;
    options.resume = o.resume;
    if (step.init_from >= 0) options.init_model = o.out / recipe.steps[step.init_from].folder / "model.pt";
    if (step.partner_from >= 0) options.partner_model = o.out / recipe.steps[step.partner_from].folder / "model.pt";
    options.interrupt = &TrainInterrupt();
    options.comm = o.comm;
    spdlog::info("{}: step {}/{}, {} env steps, writing to {}", step.stage.name, i + 1, recipe.steps.size(),
                 step.stage.env_steps, dir.string());
    const rl::StageResult result = rl::TrainStage(step_settings[i], step.stage, options);
    if (!result.completed) {
      if (folder) folder->Finish("interrupted");
      return InterruptedExitCode();
    }
    state.Finish(step.folder, FileDigest(result.model), step_settings[i]);
  }

  std::vector<Candidate> candidates = Candidates(o.out, recipe, step_settings[recipe.teacher_step]);
  FlyCandidates(o.out, settings, candidates, o.comm);
  const Candidate& chosen = Choose(candidates);
  const fs::path team = o.out / "team.pt";
  ordered_json models = ordered_json::object();
  for (const RecipeProduct& p : recipe.products)
    models[p.name] = (o.out / recipe.steps[p.step].folder / "model.pt").string();
  models["team"] = team.string();
  ordered_json steps = ordered_json::array();
  double wall_s = 0.0;
  for (const RecipeStep& step : recipe.steps) {
    const double s = StepWallSeconds(o.out / step.folder);
    wall_s += s;
    steps.push_back(
        {{"folder", step.folder}, {"stage", step.stage.name}, {"env_steps", step.stage.env_steps}, {"wall_s", s}});
  }
  if (root) {
    io::WriteFileAtomically(team, rl::ReadModelFile(chosen.file));
    const ordered_json summary = {{"recipe", o.recipe},
                                  {"commit", rl::BuildCommit()},
                                  {"seed", settings.learner.seed},
                                  {"settings_digest", rl::Digest(config::ToToml(settings))},
                                  {"red", "team:" + team.string() + "+shield"},
                                  {"red_pure", "team:" + team.string()},
                                  {"chosen",
                                   {{"file", chosen.file.string()},
                                    {"env_steps", chosen.env_steps},
                                    {"digest", chosen.digest},
                                    {"validation_win", chosen.win},
                                    {"validation_standoff", chosen.standoff},
                                    {"validation_lose", chosen.lose}}},
                                  {"models", models},
                                  {"steps", steps},
                                  {"training_wall_s", wall_s}};
    io::WriteFileAtomically(o.out / "summary.json", summary.dump(2) + "\n");
    spdlog::info(
        "recipe {}: done in {:.0f} s of training; the team {} ({} of its validation episodes lost pure); "
        "fly it as {}",
        o.recipe, wall_s, team.string(), chosen.lose, summary.at("red").get<std::string>());
  }
  if (folder) folder->Finish("finished");
  return 0;
}

}  // namespace wingman::cli
