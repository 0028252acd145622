#include "rl/trainer.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "rl/compute_platform.h"
#include "rl/learner.h"
#include "rl/model_io.h"
#include "rl/network_policy.h"
#include "rl/provenance.h"
#include "sim/actions.h"
#include "sim/engagement.h"
#include "sim/scripted.h"

namespace wingman::rl {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wingman_trainer_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

config::Settings Quick() {
  config::Settings s;
  s.learner.hidden = {64, 64};
  s.learner.batch_size = 64;
  s.learner.buffer_capacity = 20000;
  s.learner.learning_rate = 5e-4;
  s.learner.environments = 4;
  s.learner.updates_per_env_step = 0.25;
  s.learner.learning_starts = 1000;
  s.learner.target_sync_updates = 250;
  s.learner.publish_every_updates = 10;
  s.schedule.episode_time_limit_s = 150;
  s.schedule.log_every_steps = 1000000;
  return s;
}

// What TrainStage throws for these inputs ("accepted" when it throws nothing).
std::string StageErrorOf(const config::Settings& s, const StageSpec& stage, const StageOptions& o) {
  try {
    TrainStage(s, stage, o);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "accepted";
}

nlohmann::json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(Trainer, TheUpdateRatioIsEnforced) {
  config::Settings s = Quick();
  s.learner.updates_per_env_step = 0.1;
  const StageSpec stage{"pursuit-straight", Role::kPursuit, Opponent::kStraight, 6000, {}};
  StageOptions o;
  o.out = TempDir("ratio");
  const StageResult r = TrainStage(s, stage, o);
  ASSERT_TRUE(r.completed);
  EXPECT_EQ(r.env_steps, 6000);  // 4 environments, 1500 batched steps
  EXPECT_EQ(r.updates, 500);     // (6000 - 1000) * 0.1, exactly
  for (const char* f :
       {"model.pt", "metrics.csv", "reward_curve.png", "summary.json", "config.toml", "checkpoint/state.json"})
    EXPECT_TRUE(fs::exists(o.out / f)) << f;
  fs::remove_all(o.out);
}

// learner.deterministic: a short stage trained twice gives bit-identical
// weights, and on a known platform (what the weights' bits depend on beyond the
// seed and the settings) the weights are pinned, so that any change to what
// training computes (the learner, the replay, the environments, the seeding)
// shows here and is re-pinned in the commit that says why.
TEST(Trainer, TheDeterministicModeGivesBitIdenticalWeightsPinnedByAGoldenHash) {
  config::Settings s = Quick();
  s.learner.deterministic = true;
  s.learner.threads = 1;
  s.learner.publish_every_updates = 1;  // the actor flies each update's weights: the most timing could move
  const StageSpec stage{"pursuit-straight", Role::kPursuit, Opponent::kStraight, 4000, {}};
  std::vector<std::uint64_t> weights;
  for (int run = 0; run < 2; ++run) {
    StageOptions o;
    o.out = TempDir("deterministic" + std::to_string(run));
    const StageResult r = TrainStage(s, stage, o);
    ASSERT_TRUE(r.completed);
    ASSERT_EQ(r.updates, 750);  // (4000 - 1000) * 0.25
    weights.push_back(WeightsChecksum(LoadModel(r.model)));
    fs::remove_all(o.out);
  }
  const std::string hex = fmt::format("{:#018x}", weights[0]);
  EXPECT_EQ(weights[0], weights[1]) << hex << " then " << fmt::format("{:#018x}", weights[1]);
  // the platforms CI runs on; another platform checks only the two runs above
  const std::map<std::string, std::uint64_t> golden = {
      {"mlp avx512, onednn brg:avx512_core, 1 thread", 0x04a1192b896922ccull},
  };
  const std::string platform = CurrentPlatform(1, config::Gemm::kOneDnn).Describe();
  const auto pinned = golden.find(platform);
  if (pinned == golden.end()) GTEST_SKIP() << "no golden hash for \"" << platform << "\"; this platform gives " << hex;
  EXPECT_EQ(weights[0], pinned->second) << "on " << platform << " the weights are now " << hex;
}

TEST(Trainer, ResumesAnInterruptedRun) {
  config::Settings s = Quick();
  s.schedule.checkpoint_every_updates = 100;
  const fs::path out = TempDir("resume");
  std::atomic<bool> interrupt{false};
  StageSpec stage{"pursuit-straight", Role::kPursuit, Opponent::kStraight, 10000000, {}};
  StageOptions o;
  o.out = out;
  o.interrupt = &interrupt;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    interrupt = true;
  });
  const StageResult first = TrainStage(s, stage, o);
  stopper.join();
  ASSERT_FALSE(first.completed);
  ASSERT_GT(first.env_steps, 0);
  const auto state = ReadJson(out / "checkpoint" / "state.json");
  EXPECT_EQ(state["env_steps"].get<std::int64_t>(), first.env_steps);
  EXPECT_FALSE(fs::exists(out / "model.pt"));

  interrupt = false;
  stage.env_steps = first.env_steps + 4000;
  o.resume = true;
  const StageResult second = TrainStage(s, stage, o);
  ASSERT_TRUE(second.completed);
  EXPECT_GE(second.env_steps, first.env_steps + 4000);
  EXPECT_EQ(second.updates, first.updates + 750);  // (4000 - 1000 warm-up) * 0.25
  EXPECT_GT(second.episodes, first.episodes);
  // the metrics of both runs are in one file
  std::ifstream metrics(out / "metrics.csv");
  std::string line;
  int rows = -1;
  while (std::getline(metrics, line)) ++rows;
  EXPECT_EQ(rows, second.episodes);

  // a checkpoint of another stage or architecture is refused
  StageSpec other = stage;
  other.name = "pursuit-circle";
  EXPECT_THROW(TrainStage(s, other, o), ModelError);
  config::Settings wide = s;
  wide.learner.hidden = {128};
  EXPECT_THROW(TrainStage(wide, stage, o), ModelError);
  // and so is one written under other settings
  config::Settings faster = s;
  faster.learner.learning_rate = 1e-3;
  try {
    TrainStage(faster, stage, o);
    FAIL() << "resumed under other settings";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("written under other settings"), std::string::npos) << e.what();
  }
  fs::remove_all(out);
}

TEST(Trainer, AnErrorInTheActorEndsTheStageWithItsMessageAndKeepsTheCheckpoint) {
  config::Settings s = Quick();
  // no blue can be placed 9 km from the red in a 10 m box: the actor's environments throw
  s.model.init.vacuum_x_m = s.model.init.vacuum_y_m = s.model.init.vacuum_z_m = 1.0;
  s.model.init.box_x_m = s.model.init.box_y_m = s.model.init.box_z_m = 10.0;
  s.model.init.min_separation_m = 9000.0;
  const StageSpec stage{"pursuit-straight", Role::kPursuit, Opponent::kStraight, 4000, {}};
  StageOptions o;
  o.out = TempDir("actor_error");
  try {
    TrainStage(s, stage, o);
    FAIL() << "the actor's error was lost";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("could not place a blue UAV"), std::string::npos) << e.what();
  }
  // the stage's first checkpoint is whole and resumable; no model was written
  EXPECT_TRUE(fs::exists(o.out / "checkpoint" / "online.pt"));
  EXPECT_EQ(ReadJson(o.out / "checkpoint" / "state.json")["env_steps"], 0);
  EXPECT_FALSE(fs::exists(o.out / "model.pt"));
  fs::remove_all(o.out);
}

TEST(Trainer, QuickTrainingBeatsARandomPolicyAgainstTheStraightTarget) {
  const config::Settings s = Quick();
  const StageSpec stage{"pursuit-straight", Role::kPursuit, Opponent::kStraight, 60000, {}};
  StageOptions o;
  o.out = TempDir("improves");
  const StageResult r = TrainStage(s, stage, o);
  ASSERT_TRUE(r.completed);
  NetworkPolicy trained(r.model, "pursuit:quick");
  sim::RandomPolicy random;
  sim::StraightPolicy target;
  auto wins = [&](sim::Policy& red) {
    int n = 0;
    for (std::uint64_t seed = 1000; seed < 1030; ++seed) {
      sim::Engagement e(s.model, sim::Scenario{1, 1}, 300.0, seed);
      n += sim::RunEngagement(e, red, target, seed) == sim::Outcome::kWin ? 1 : 0;
    }
    return n;
  };
  const int trained_wins = wins(trained);
  const int random_wins = wins(random);
  EXPECT_GE(trained_wins, 15) << "of 30";
  EXPECT_GT(trained_wins, random_wins + 10);
  fs::remove_all(o.out);
}

TEST(Trainer, MultiUavTurnTrainsOneRoleBesideTheFrozenOther) {
  const config::Settings s = Quick();
  const fs::path dir = TempDir("multi");
  fs::create_directories(dir);
  SaveModel(QNetwork(sim::kObservationSize, std::vector<std::int64_t>{16}, sim::kActionCount), "bait", dir / "bait.pt");
  StageSpec stage = FindStage("multi-pursuit", s.schedule);
  stage.env_steps = 3000;
  StageOptions o;
  o.out = dir / "turn";
  o.partner_model = dir / "bait.pt";
  const StageResult r = TrainStage(s, stage, o);
  ASSERT_TRUE(r.completed);
  EXPECT_EQ(r.env_steps, 3000);
  EXPECT_EQ(r.updates, 500);  // (3000 - 1000) * 0.25
  EXPECT_GT(r.episodes, 0);
  const nlohmann::json summary = ReadJson(o.out / "summary.json");
  EXPECT_EQ(summary["scenarios"], "2v1,2v2,3v2");
  EXPECT_EQ(summary["partner_model"], (dir / "bait.pt").string());
  ModelInfo info;
  LoadModel(r.model, &info);
  EXPECT_EQ(info.role, "pursuit");

  // the partner must exist and be of the other role
  StageOptions missing = o;
  missing.partner_model.clear();
  EXPECT_THROW(TrainStage(s, stage, missing), ModelError);
  StageOptions wrong = o;
  SaveModel(QNetwork(sim::kObservationSize, std::vector<std::int64_t>{16}, sim::kActionCount), "pursuit", dir / "p.pt");
  wrong.partner_model = dir / "p.pt";
  const std::string wrong_role = StageErrorOf(s, stage, wrong);
  EXPECT_NE(wrong_role.find("expected a bait one"), std::string::npos) << wrong_role;
  EXPECT_THROW(TrainStage(s, stage, wrong), ModelError);

  // with no roles no red flies a bait: the turn needs none, and one named (here of the wrong
  // role) is neither loaded nor recorded
  config::Settings no_roles = s;
  no_roles.schedule.multi_roles = config::MultiRoles::kNone;
  for (const fs::path& partner : {fs::path(), dir / "p.pt"}) {
    StageOptions alone = o;
    alone.partner_model = partner;
    alone.out = dir / ("no-roles" + std::to_string(partner.empty()));
    const StageResult rn = TrainStage(no_roles, stage, alone);
    ASSERT_TRUE(rn.completed) << partner;
    EXPECT_EQ(rn.updates, 500);
    EXPECT_EQ(ReadJson(alone.out / "summary.json")["partner_model"], "") << partner;
  }

  // an extended learner with a single learner: its fellows fly the (widened)
  // paper model it starts from, beside the paper-preset partner
  config::Settings ext = s;
  ext.learner.observation = sim::ObservationPreset::kExtended;
  ext.schedule.multi_single_learner = true;
  SaveModel(QNetwork(sim::kObservationSize, ext.learner.hidden, sim::kActionCount), "pursuit", dir / "start.pt");
  StageOptions single = o;
  single.out = dir / "single";
  const std::string no_start = StageErrorOf(ext, stage, single);
  EXPECT_NE(no_start.find("needs the model the stage starts from"), std::string::npos) << no_start;
  single.init_model = dir / "start.pt";
  const StageResult rs = TrainStage(ext, stage, single);
  ASSERT_TRUE(rs.completed);
  EXPECT_EQ(rs.updates, 500);
  EXPECT_EQ(LoadModel(rs.model)->inputs(), sim::kExtendedObservationSize);
}

// A short 2v1 turn without roles (1 600 env steps, updates from 800 on): the
// teacher turn at test size.
config::Settings TeacherTurnSettings() {
  config::Settings s = Quick();
  s.schedule.multi_roles = config::MultiRoles::kNone;
  s.schedule.multi_scenarios = {{2, 1}};
  s.schedule.episode_time_limit_s = 60;
  s.learner.learning_starts = 800;
  return s;
}
StageSpec TeacherTurn(const config::Settings& s) {
  StageSpec stage = FindStage("multi-pursuit", s.schedule);
  stage.env_steps = 1600;
  return stage;
}

TEST(Trainer, ATeacherTurnBehindTheShieldTrainsAndItsLeversNeedTheShield) {
  config::Settings s = TeacherTurnSettings();
  const fs::path dir = TempDir("teacher");
  const StageSpec stage = TeacherTurn(s);
  StageOptions o;
  o.out = dir / "turn";
  config::Settings unshielded = s;
  unshielded.schedule.teacher.lesson = true;
  const std::string e = StageErrorOf(unshielded, stage, o);
  EXPECT_NE(e.find("expected schedule.shield = true"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(o.out / "checkpoint")) << "written before the check";
  config::Settings margin = s;
  margin.learner.margin_loss_weight = 1.0;
  EXPECT_NE(StageErrorOf(margin, stage, o).find("expected schedule.shield = true"), std::string::npos);

  config::Settings taught = s;
  taught.schedule.shield = true;
  taught.schedule.teacher.lesson = true;
  taught.schedule.teacher.anneal_fraction = 0.5;
  taught.learner.margin_loss_weight = 1.0;
  const StageResult r = TrainStage(taught, stage, o);
  ASSERT_TRUE(r.completed);
  EXPECT_EQ(r.updates, 200);  // (1600 - 800) * 0.25: lessons add transitions, not env steps
  // the model says where it came from
  const nlohmann::json p = ReadProvenance(r.model);
  EXPECT_EQ(p["stage"], "multi-pursuit");
  EXPECT_EQ(p["seed"], taught.learner.seed);
  EXPECT_EQ(p["env_steps"], 1600);
  EXPECT_EQ(p["settings_toml"], config::ToToml(taught));
  EXPECT_TRUE(p["init_model"].is_null());  // random weights
  fs::remove_all(dir);
}

// learner.loss = imitation: the learner flies alone, watched by the shield, and
// learns its choices; the combinations that cannot teach are refused first
TEST(Trainer, AnImitationTurnLearnsTheShieldsChoicesAndItsWrongCombinationsAreRefused) {
  config::Settings s = TeacherTurnSettings();
  s.learner.loss = config::Loss::kImitation;
  const fs::path dir = TempDir("imitation");
  const StageSpec stage = TeacherTurn(s);
  StageOptions o;
  o.out = dir / "turn";
  auto refused = [&](const config::Settings& bad, const std::string& expected) {
    const std::string e = StageErrorOf(bad, stage, o);
    EXPECT_NE(e.find(expected), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(o.out / "checkpoint")) << "written before the check";
  };
  refused(s, "expected schedule.shield = true");
  config::Settings shielded = s;
  shielded.schedule.shield = true;
  config::Settings unwatched = shielded;
  unwatched.schedule.teacher.anneal_fraction = 0.5;
  refused(unwatched, "expected teacher.shadow = true");
  config::Settings with_lesson = shielded;
  with_lesson.schedule.teacher.lesson = true;
  refused(with_lesson, "expected teacher.lesson = false and learner.margin_loss_weight = 0");

  config::Settings watched = unwatched;
  watched.schedule.teacher.shadow = true;
  const StageResult r = TrainStage(watched, stage, o);
  ASSERT_TRUE(r.completed);
  EXPECT_EQ(r.updates, 200);
  fs::remove_all(dir);
}

TEST(Trainer, TheSelfPlayPoolIsCheckedBeforeTheStageStarts) {
  config::Settings s = Quick();
  const fs::path dir = TempDir("selfplay");
  fs::create_directories(dir);
  SaveModel(QNetwork(sim::kObservationSize, std::vector<std::int64_t>{16}, sim::kActionCount), "pursuit", dir / "p.pt");
  SaveModel(QNetwork(sim::kObservationSize, std::vector<std::int64_t>{16}, sim::kActionCount), "bait", dir / "b.pt");
  StageSpec stage = FindStage("pursuit-matrix", s.schedule);
  stage.env_steps = 2000;
  StageOptions o;
  o.out = dir / "run";
  s.schedule.self_play_models = {(dir / "p.pt").string()};
  s.schedule.self_play_share = 0.5;
  ASSERT_TRUE(TrainStage(s, stage, o).completed);  // a pool of one small pursuer
  auto error_of = [&](const config::Settings& bad) {
    StageOptions fresh = o;
    fresh.out = dir / "bad";
    const std::string e = StageErrorOf(bad, stage, fresh);
    EXPECT_FALSE(fs::exists(fresh.out / "checkpoint")) << "written before the check";
    return e;
  };
  config::Settings bait = s;
  bait.schedule.self_play_models = {(dir / "b.pt").string()};
  EXPECT_NE(error_of(bait).find("b.pt holds a bait policy, expected a pursuit one"), std::string::npos)
      << error_of(bait);
  config::Settings missing = s;
  missing.schedule.self_play_models = {(dir / "absent.pt").string()};
  EXPECT_NE(error_of(missing).find("absent.pt: model file not found"), std::string::npos) << error_of(missing);
  config::Settings no_share = s;
  no_share.schedule.self_play_share = 0.0;
  EXPECT_NE(error_of(no_share).find("expected both set"), std::string::npos) << error_of(no_share);
  config::Settings both = Quick();
  both.schedule.multi_single_learner = true;
  both.schedule.multi_roles = config::MultiRoles::kReallocated;
  EXPECT_NE(error_of(both).find("schedule.multi_single_learner with schedule.multi_roles = reallocated: expected fixed "
                                "or none"),
            std::string::npos)
      << error_of(both);
  config::Settings no_roles = Quick();
  no_roles.schedule.multi_roles = config::MultiRoles::kNone;
  StageOptions bait_turn = o;
  bait_turn.out = dir / "bait-turn";
  const std::string no_bait = StageErrorOf(no_roles, FindStage("multi-bait", no_roles.schedule), bait_turn);
  EXPECT_NE(no_bait.find("multi-bait: schedule.multi_roles = none leaves no bait to train"), std::string::npos)
      << no_bait;
  EXPECT_FALSE(fs::exists(bait_turn.out / "checkpoint"));
  fs::remove_all(dir);
}

TEST(Trainer, ScheduleAndStages) {
  const config::ScheduleConfig sc;
  const auto stages = OneVsOneSchedule(sc);
  ASSERT_EQ(stages.size(), 10u);
  EXPECT_EQ(stages[0].name, "pursuit-straight");
  EXPECT_EQ(stages[3].env_steps, 600000);
  EXPECT_EQ(stages[9].name, "bait-matrix");
  EXPECT_EQ(FindStage("bait-circle", sc).role, Role::kBait);
  EXPECT_THROW(FindStage("pursuit-loop", sc), std::invalid_argument);
  config::LearnerConfig lc;
  EXPECT_DOUBLE_EQ(EnvironmentEpsilon(lc, 0, 8), 0.4);
  config::ScheduleConfig two_rounds;
  two_rounds.multi_rounds = 2;
  const auto turns = MultiSchedule(two_rounds);
  ASSERT_EQ(turns.size(), 4u);
  EXPECT_EQ(turns[0].name, "multi-pursuit-1");
  EXPECT_EQ(turns[0].scenarios.size(), 3u);
  EXPECT_EQ(turns[1].name, "multi-bait-1");
  EXPECT_EQ(turns[1].scenarios.size(), 2u);  // 2v1 has no bait
  EXPECT_EQ(turns[3].name, "multi-bait-2");
  EXPECT_EQ(FindStage("multi-bait", sc).role, Role::kBait);
  two_rounds.multi_scenarios = sim::ParseScenarioList("2v1,3v1");
  EXPECT_THROW(MultiSchedule(two_rounds), std::invalid_argument);  // no bait anywhere
  two_rounds.multi_roles = config::MultiRoles::kNone;              // pursuit turns only, so no bait is needed
  const auto pursuit_turns = MultiSchedule(two_rounds);
  ASSERT_EQ(pursuit_turns.size(), 2u);
  EXPECT_EQ(pursuit_turns[0].name, "multi-pursuit-1");
  EXPECT_EQ(pursuit_turns[1].name, "multi-pursuit-2");
  EXPECT_NEAR(EnvironmentEpsilon(lc, 7, 8), std::pow(0.4, 8.0), 1e-12);
}

}  // namespace
}  // namespace wingman::rl
