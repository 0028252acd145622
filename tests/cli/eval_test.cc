#include "cli/eval.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli/errors.h"

namespace wingman::cli {
namespace {

EvalOptions Small() {
  EvalOptions o;
  o.scenarios = {"1v1", "2v1"};
  o.red = "straight";
  o.blue = "matrix";
  o.time_limits_s = {30.0, 120.0};
  o.episodes = 6;
  o.seed = 40;
  o.jobs = 2;
  return o;
}

TEST(Eval, EveryCellCountsEveryEpisode) {
  const EvalOptions o = Small();
  const auto rows = Evaluate(o, config::Settings{});
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].scenario, "1v1");
  EXPECT_EQ(rows[1].time_limit_s, 120.0);
  EXPECT_EQ(rows[2].scenario, "2v1");
  for (const EvalRow& r : rows) EXPECT_EQ(r.win + r.standoff + r.lose, 6);
  // a longer limit only turns standoffs into decisions: the same seeds fly the same
  EXPECT_GE(rows[1].lose, rows[0].lose);
  EXPECT_GE(rows[1].win, rows[0].win);
  EXPECT_GT(rows[1].lose, 0);  // a matrix-game blue catches straight-flying reds in 2 minutes
}

TEST(Eval, SurvivalAndDistanceOfTheRedTeam) {
  EvalOptions o = Small();
  o.scenarios = {"1v1"};
  o.time_limits_s = {200.0};
  const auto rows = Evaluate(o, config::Settings{});
  ASSERT_EQ(rows.size(), 1u);
  // 1v1: the red UAV survives exactly the episodes it did not lose (no collisions here)
  EXPECT_DOUBLE_EQ(rows[0].red_survival, static_cast<double>(rows[0].episodes - rows[0].lose) / rows[0].episodes);
  EXPECT_GT(rows[0].mean_distance_m, 800.0);
  EXPECT_LT(rows[0].mean_distance_m, 20000.0);
}

TEST(Eval, ResultsDoNotDependOnTheThreadCount) {
  EvalOptions one = Small(), two = Small();
  one.jobs = 1;
  two.jobs = 2;
  const auto a = Evaluate(one, config::Settings{});
  const auto b = Evaluate(two, config::Settings{});
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].win, b[i].win);
    EXPECT_EQ(a[i].lose, b[i].lose);
    EXPECT_DOUBLE_EQ(a[i].mean_duration_s, b[i].mean_duration_s);
  }
}

TEST(Eval, WinratesJsonHasTheDocumentedShape) {
  const EvalOptions o = Small();
  const auto rows = Evaluate(o, config::Settings{});
  const auto doc = nlohmann::json::parse(WinratesJson(o, rows));
  EXPECT_EQ(doc["red"], "straight");
  EXPECT_EQ(doc["blue"], "matrix");
  EXPECT_EQ(doc["seed"], 40);
  ASSERT_EQ(doc["rows"].size(), 4u);
  for (const char* key : {"scenario", "time_limit_s", "episodes", "win", "standoff", "lose"})
    EXPECT_TRUE(doc["rows"][0].contains(key)) << key;
  EXPECT_EQ(doc["rows"][3]["scenario"], "2v1");
  const std::string md = WinratesMarkdown(o, rows);
  EXPECT_NE(md.find("| 2v1 | 120 s | 6 |"), std::string::npos) << md;
}

TEST(Eval, MarkdownPutsThePaperTablesBesideOurs) {
  EvalOptions o = Small();
  o.scenarios = {"2v1"};
  o.time_limits_s = {60.0, 300.0};
  EvalRow a{"2v1", 60.0, 100, 30, 70, 0}, b{"2v1", 300.0, 100, 90, 10, 0};
  const std::string md = WinratesMarkdown(o, {a, b});
  EXPECT_NE(md.find("| 2v1 | 60 s | 100 | 30 | 70 | 0 | 26/74/0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 2v1 | 300 s | 100 | 90 | 10 | 0 | 89/11/0 |"), std::string::npos) << md;
  // winrates.json carries the same figures, for the scripts that tabulate it
  const auto doc = nlohmann::json::parse(WinratesJson(o, {a, b}));
  EXPECT_EQ(doc["rows"][0]["paper"], nlohmann::json({{"win", 26}, {"standoff", 74}, {"lose", 0}}));
  EXPECT_EQ(doc["rows"][1]["paper"]["win"], 89);
  EvalRow off_table{"2v1", 120.0, 100, 50, 50, 0};  // no such cell in the paper
  EXPECT_FALSE(nlohmann::json::parse(WinratesJson(o, {off_table}))["rows"][0].contains("paper"));
  o.blue = "straight";  // the paper's tables are against the matrix game only
  EXPECT_EQ(WinratesMarkdown(o, {a}).find("26/74/0"), std::string::npos);
  EXPECT_FALSE(nlohmann::json::parse(WinratesJson(o, {a}))["rows"][0].contains("paper"));
}

TEST(Eval, EpisodeRecordsAgreeWithTheTable) {
  const EvalOptions o = Small();
  std::vector<EpisodeRecord> episodes;
  const auto rows = Evaluate(o, config::Settings{}, &episodes);
  ASSERT_EQ(episodes.size(), 4u * 6u);
  for (std::size_t c = 0; c < rows.size(); ++c) {
    int lose = 0, red_removed = 0, red_removed_in_losses = 0;
    for (int k = 0; k < 6; ++k) {
      const EpisodeRecord& e = episodes[c * 6 + k];
      EXPECT_EQ(e.scenario, rows[c].scenario);
      EXPECT_EQ(e.seed, o.seed + k);
      lose += e.outcome == sim::Outcome::kLose ? 1 : 0;
      int reds_lost = 0;
      for (const Removal& r : e.removals) {
        EXPECT_LE(r.t_s, e.duration_s + 1e-9);
        if (r.team != sim::Team::kRed) continue;
        ++reds_lost;
        // a straight-flying red against the matrix game is removed by the blue it flies against
        // (1v1) or by a blue: never by leaving the airspace
        EXPECT_NE(r.cause, sim::RemovalCause::kAirspaceExit);
      }
      red_removed += reds_lost;
      if (e.outcome == sim::Outcome::kLose) {
        red_removed_in_losses += reds_lost;
        EXPECT_EQ(reds_lost, rows[c].scenario == "1v1" ? 1 : 2);  // every red is gone
      }
    }
    EXPECT_EQ(lose, rows[c].lose);
    int table = 0, table_in_losses = 0;
    for (int n : rows[c].red_removals) table += n;
    for (int n : rows[c].red_removals_in_losses) table_in_losses += n;
    EXPECT_EQ(table, red_removed);
    EXPECT_EQ(table_in_losses, red_removed_in_losses);
  }
  const std::string csv = EpisodesCsv(episodes);
  EXPECT_EQ(csv.rfind("scenario,time_limit_s,seed,outcome,duration_s,removal_t_s,victim,by,cause,shield_decisions,"
                      "shield_overrides\n",
                      0),
            0u);
  EXPECT_NE(csv.find(",red0,blue0,intercepted_by_target,,\n"), std::string::npos) << csv;
  const std::string md = LossCausesMarkdown(rows);
  EXPECT_NE(md.find("| 1v1 | 120 s | " + std::to_string(rows[1].lose) + " | " +
                    std::to_string(rows[1].red_removals_in_losses[0]) + " ("),
            std::string::npos)
      << md;
}

TEST(Eval, AnEpisodeWithoutRemovalsIsOneRow) {
  EpisodeRecord e{"1v1", 60.0, 3, sim::Outcome::kStandoff, 60.0, {"red0", "blue0"}, {}};
  EXPECT_EQ(
      EpisodesCsv({e}),
      "scenario,time_limit_s,seed,outcome,duration_s,removal_t_s,victim,by,cause,shield_decisions,shield_overrides\n"
      "1v1,60,3,standoff,60.0,,,,,,\n");
  e.outcome = sim::Outcome::kLose;
  e.removals = {{12.34, 0, sim::Team::kRed, -1, sim::RemovalCause::kAirspaceExit}};
  EXPECT_NE(EpisodesCsv({e}).find("1v1,60,3,lose,60.0,12.3,red0,,airspace_exit,,\n"), std::string::npos);
  e.shield_decisions = 24;
  e.shield_overrides = 3;
  EXPECT_NE(EpisodesCsv({e}).find("1v1,60,3,lose,60.0,12.3,red0,,airspace_exit,24,3\n"), std::string::npos);
}

#ifdef WINGMAN_WITH_TORCH  // model-flown specs
TEST(Eval, AShieldedRedCountsItsOverrides) {
  EvalOptions o = Small();
  o.scenarios = {"2v1"};
  o.time_limits_s = {60.0};
  o.episodes = 3;
  o.red = "team:" + std::string(WINGMAN_SOURCE_DIR "/models/team.pt") + "+shield";
  std::vector<EpisodeRecord> episodes;
  const std::vector<EvalRow> rows = Evaluate(o, config::Settings{}, &episodes);
  std::int64_t decisions = 0, overrides = 0;
  for (const EpisodeRecord& e : episodes) {
    ASSERT_GT(e.shield_decisions, 0);  // every episode flies some decisions behind it
    EXPECT_LE(e.shield_overrides, e.shield_decisions);
    decisions += e.shield_decisions;
    overrides += e.shield_overrides;
  }
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].shield_decisions, decisions);
  EXPECT_EQ(rows[0].shield_overrides, overrides);
  EXPECT_NE(WinratesJson(o, rows).find("\"shield_override_rate\""), std::string::npos);
  EXPECT_NE(WinratesMarkdown(o, rows).find("shield overrides"), std::string::npos);
  o.red = "team:" + std::string(WINGMAN_SOURCE_DIR "/models/team.pt");  // pure: no count
  const std::vector<EvalRow> pure = Evaluate(o, config::Settings{}, &episodes);
  EXPECT_EQ(pure[0].shield_decisions, -1);
  EXPECT_EQ(episodes[0].shield_decisions, -1);
  EXPECT_EQ(WinratesJson(o, pure).find("shield_override_rate"), std::string::npos);
}
#endif

TEST(Eval, BadOptionsAreUsageErrors) {
  EvalOptions o = Small();
  o.scenarios = {"2v2", "4x4"};
  EXPECT_THROW(Evaluate(o, config::Settings{}), UsageError);
  o = Small();
  o.time_limits_s = {60.0, -1.0};
  EXPECT_THROW(Evaluate(o, config::Settings{}), UsageError);
  o = Small();
  o.episodes = 0;
  EXPECT_THROW(Evaluate(o, config::Settings{}), UsageError);
  o = Small();
  o.red = "pursuit";
  EXPECT_THROW(Evaluate(o, config::Settings{}), UsageError);
}

}  // namespace
}  // namespace wingman::cli
