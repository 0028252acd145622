// End-to-end checks of `wingman compare`: two training seeds, their snapshots
// flown greedily on held-out seeds, the tables and plots, and its errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/cli_support.h"
#include "cli/compare.h"

namespace {

namespace fs = std::filesystem;

using wingman::testing::CountLines;
using wingman::testing::Result;
using wingman::testing::RunWingman;
using wingman::testing::Slurp;
using wingman::testing::TempDir;

#ifdef WINGMAN_WITH_TORCH  // compare is built with LibTorch only
TEST(MeanGreedyCurve, AveragesSeedsPerPeriodAndSkipsPeriodsNotAllReached) {
  using wingman::cli::GreedyPoint;
  using wingman::cli::MeanGreedyCurve;
  // seed 1 snapshots a few steps late; seed 2's second one came late in its period
  // (after a resume) and it has no period 3 yet; the empty curve (no snapshots)
  // does not count
  const std::vector<std::vector<GreedyPoint>> curves = {
      {{1003, 10.0, 4, 6, 0}, {2001, 20.0, 6, 4, 0}, {3000, 30.0, 8, 2, 0}},
      {{1000, 12.0, 2, 8, 0}, {2999, 24.0, 7, 3, 0}},
      {}};
  const auto by_steps = MeanGreedyCurve(curves, false, 10, 1000);
  ASSERT_EQ(by_steps.size(), 2u);
  EXPECT_DOUBLE_EQ(by_steps[0].first, 1000.0);
  EXPECT_DOUBLE_EQ(by_steps[0].second, 0.3);  // (4 + 2) / 2 of 10
  EXPECT_DOUBLE_EQ(by_steps[1].first, 2000.0);
  EXPECT_DOUBLE_EQ(by_steps[1].second, 0.65);  // (6 + 7) / 2
  const auto by_wall = MeanGreedyCurve(curves, true, 10, 1000);
  EXPECT_DOUBLE_EQ(by_wall[1].first, 22.0);
}

const std::string kQuick = std::string(WINGMAN_SOURCE_DIR) + "/configs/quick.toml";

TEST(CompareCommand, GreedyCurvesOverTwoSeeds) {
  const fs::path out = TempDir("compare_greedy");
  const Result r = RunWingman("compare --config " + kQuick +
                              " --stage pursuit-straight --steps 3000 --algorithms "
                              "double_dqn --seeds 2 --eval-episodes 4 --eval-seed 40001 --snapshots 2 --out " +
                              out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* seed : {"seed-1", "seed-2"}) {
    const fs::path run = out / "double_dqn" / seed;
    // a snapshot once 1500 steps are reached (the actor may be a few steps past)
    // and the final model at 3000, each flown 4 times
    EXPECT_EQ(Slurp(run / "snapshots.csv").substr(0, 29), "env_steps,updates,wall_s,file");
    const std::string greedy = Slurp(run / "greedy.csv");
    ASSERT_EQ(CountLines(greedy), 3) << greedy;
    const std::string first = greedy.substr(greedy.find('\n') + 1);
    const long steps = std::stol(first.substr(0, first.find(',')));
    EXPECT_GE(steps, 1500) << greedy;
    EXPECT_LT(steps, 1600) << greedy;
    EXPECT_NE(greedy.find("\n3000,"), std::string::npos) << greedy;
    EXPECT_TRUE(fs::exists(run / "snapshots" / ("model-" + std::to_string(steps) + ".pt")));
  }
  const auto json = nlohmann::json::parse(Slurp(out / "compare.json"));
  ASSERT_EQ(json["rows"].size(), 2u);
  EXPECT_EQ(json["rows"][1]["seed"], 2);
  ASSERT_EQ(json["rows"][0]["greedy"].size(), 2u);
  const auto& last = json["rows"][0]["greedy"][1];
  EXPECT_EQ(last["win"].get<int>() + last["standoff"].get<int>() + last["lose"].get<int>(), 4);
  const std::string md = Slurp(out / "compare.md");
  EXPECT_NE(md.find("seeds 40001..40004 (held out)"), std::string::npos) << md;
  for (const char* png :
       {"compare_steps.png", "compare_wall.png", "compare_greedy_steps.png", "compare_greedy_wall.png"})
    EXPECT_GT(fs::file_size(out / png), 1000u) << png;
  fs::remove_all(out);
}

#endif

}  // namespace
