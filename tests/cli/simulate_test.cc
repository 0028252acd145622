// End-to-end checks of `wingman simulate`: the binary, its outputs and its errors.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/cli_support.h"

namespace {

namespace fs = std::filesystem;

using wingman::testing::CountLines;
using wingman::testing::Result;
using wingman::testing::RunWingman;
using wingman::testing::Slurp;
using wingman::testing::TempDir;

TEST(Simulate, WritesAllFourOutputs) {
  const fs::path out = TempDir("outputs");
  const Result r =
      RunWingman("simulate --scenario 2v2 --red matrix --blue matrix --seed 7 --time-limit 120 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"summary.json", "trajectory.csv", "replay.acmi", "tracks.png", "config.toml"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto summary = nlohmann::json::parse(Slurp(out / "summary.json"));
  EXPECT_EQ(summary["scenario"], "2v2");
  EXPECT_EQ(summary["seed"], 7);
  EXPECT_EQ(summary["time_limit_s"], 120.0);
  const std::string outcome = summary["outcome"];
  EXPECT_TRUE(outcome == "win" || outcome == "standoff" || outcome == "lose") << outcome;
  EXPECT_LE(summary["duration_s"].get<double>(), 120.0 + 1e-9);
  for (const auto& ev : summary["events"]) {
    EXPECT_TRUE(ev.contains("t_s") && ev.contains("kind") && ev.contains("by") && ev.contains("target"));
  }
  const std::string csv = Slurp(out / "trajectory.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t_s,uav,team,x_m,y_m,z_m,v_mps,gamma_rad,psi_rad,nx,nz,phi_rad,alive");
  EXPECT_EQ(Slurp(out / "replay.acmi").rfind("FileType=text/acmi/tacview", 0), 0u);
  EXPECT_NE(r.output.find(out.string()), std::string::npos) << "says where it wrote";
  fs::remove_all(out);
}

TEST(Simulate, SameSeedSameOutputs) {
  const fs::path a = TempDir("seed_a"), b = TempDir("seed_b");
  ASSERT_EQ(RunWingman("simulate --scenario 3v2 --red random --seed 3 --time-limit 60 --out " + a.string()).code, 0);
  ASSERT_EQ(RunWingman("simulate --scenario 3v2 --red random --seed 3 --time-limit 60 --out " + b.string()).code, 0);
  EXPECT_EQ(Slurp(a / "trajectory.csv"), Slurp(b / "trajectory.csv"));
  EXPECT_EQ(Slurp(a / "summary.json"), Slurp(b / "summary.json"));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Simulate, EveryPolicyPairAndScenarioRuns) {
  const fs::path out = TempDir("pairs");
  for (const char* scenario : {"1v1", "2v1", "2v2", "3v2"}) {
    for (const char* red : {"matrix", "straight", "circle", "random"}) {
      for (const char* blue : {"matrix", "straight", "circle", "random"}) {
        const Result r = RunWingman(std::string("simulate --time-limit 20 --scenario ") + scenario + " --red " + red +
                                    " --blue " + blue + " --out " + out.string());
        ASSERT_EQ(r.code, 0) << scenario << " " << red << " " << blue << ": " << r.output;
        const auto summary = nlohmann::json::parse(Slurp(out / "summary.json"));
        EXPECT_EQ(summary["scenario"], scenario);
      }
    }
  }
  fs::remove_all(out);
}

TEST(Simulate, BadArgumentsGetOneLineAndANonZeroExit) {
  const fs::path out = TempDir("bad");
  struct Case {
    std::string args, expected;
  };
  const Case cases[] = {
      {"simulate --scenario 2x2", "unknown scenario '2x2'"},
      {"simulate --red spiral", "unknown policy 'spiral' for --red"},
      {"simulate --blue x", "unknown policy 'x' for --blue"},
      {"simulate --time-limit -5", "--time-limit"},
      {"simulate --set flight.nope=1", "key 'flight.nope' is unknown"},
      {"simulate --set flight.substep_s=-1", "out of range"},
      {"simulate --config /nonexistent.toml", "/nonexistent.toml: no such config file"},
      {"simulate --seed banana", "--seed"},
      {"simulate --bogus", "bogus"},
      {"fly", "fly"},
  };
  for (const Case& c : cases) {
    const Result r = RunWingman(c.args + " --out " + out.string());
    EXPECT_NE(r.code, 0) << c.args;
    EXPECT_EQ(CountLines(r.output), 1) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

TEST(Simulate, ConfigOverridesReachTheModel) {
  const fs::path out = TempDir("override");
  ASSERT_EQ(
      RunWingman("simulate --scenario 1v1 --time-limit 10 --set interception.range_m=900 --out " + out.string()).code,
      0);
  EXPECT_NE(Slurp(out / "config.toml").find("range_m = 900"), std::string::npos);
  fs::remove_all(out);
}

TEST(EvalCommand, WritesTablesAndOneReplayPerScenario) {
  const fs::path out = TempDir("eval");
  const Result r = RunWingman(
      "eval --scenarios 1v1,2v1 --red straight --blue matrix --time-limits 20,40 --episodes 3 --seed 5 --out " +
      out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto doc = nlohmann::json::parse(Slurp(out / "winrates.json"));
  EXPECT_EQ(doc["rows"].size(), 4u);
  EXPECT_EQ(doc["seed"], 5);
  EXPECT_TRUE(fs::exists(out / "winrates.md"));
  for (const char* s : {"1v1", "2v1"}) {
    EXPECT_TRUE(fs::exists(out / s / "replay.acmi")) << s;
    EXPECT_TRUE(fs::exists(out / s / "tracks.png")) << s;
  }
  EXPECT_NE(r.output.find("| 2v1 | 40 s | 3 |"), std::string::npos) << r.output;
  const Result bad = RunWingman("eval --scenarios 2v2,9x9 --out " + out.string());
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.output.find("unknown scenario '9x9'"), std::string::npos) << bad.output;
  const Result missing = RunWingman("eval --red pursuit:/nonexistent/model.pt --out " + out.string());
  EXPECT_NE(missing.code, 0);
  EXPECT_EQ(CountLines(missing.output), 1) << missing.output;
  fs::remove_all(out);
}

#ifdef WINGMAN_WITH_TORCH
TEST(TrainCommand, BadInputIsOneLine) {
  const fs::path out = TempDir("train_bad");
  struct Case {
    std::string args, expected;
  };
  const std::string quick = std::string(WINGMAN_SOURCE_DIR) + "/configs/quick.toml";
  const Case cases[] = {
      {"train --config " + quick + " --stage pursuit-loop", "unknown stage 'pursuit-loop'"},
      {"train --config " + quick + " --init /nonexistent.pt", "/nonexistent.pt: model file not found"},
      {"train --config " + quick + " --set learner.hidden=64,x", "learner.hidden"},
      {"train --config " + quick + " --set learner.algorithm=ppo", "expected one of dqn, double_dqn"},
      {"simulate --red pursuit:/nonexistent.pt", "/nonexistent.pt: model file not found"},
      {"compare --config " + quick + " --algorithms dqn,a3c", "unknown algorithm 'a3c'"},
      {"compare --config " + quick + " --seeds 0", "--seeds 0: expected 1 to 100"},
      {"compare --config " + quick + " --eval-episodes -1", "--eval-episodes -1: expected 0"},
      {"compare --config " + quick + " --snapshots 0", "--snapshots 0: expected 1 to 1000"},
      {"compare --config " + quick + " --stage multi-pursuit", "greedy curves are for the 1v1 stages"},
      {"train --config " + quick + " --stage pursuit-straight --resume", "--resume: nothing to resume in"},
      {"train --config " + quick + " --stage multi-pursuit --pursuit " + std::string(WINGMAN_SOURCE_DIR) +
           "/models/team-pursuit.pt --bait /nonexistent.pt",
       "--bait /nonexistent.pt: model file not found"},
      // the note that no red flies the --bait comes after the usage checks, not before their error
      {"train --config " + quick + " --stage multi-pursuit --pursuit " + std::string(WINGMAN_SOURCE_DIR) +
           "/models/team-pursuit.pt --bait /nonexistent.pt --set schedule.multi_roles=none --resume",
       "--resume: nothing to resume in"},
  };
  for (const Case& c : cases) {
    const Result r = RunWingman(c.args + " --out " + out.string());
    EXPECT_NE(r.code, 0) << c.args;
    EXPECT_EQ(CountLines(r.output), 1) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << ": " << r.output;
  }
  fs::remove_all(out);
}

TEST(TrainCommand, AQuickStageRunsAndItsModelFlies) {
  const fs::path out = TempDir("train_quick");
  const std::string quick = std::string(WINGMAN_SOURCE_DIR) + "/configs/quick.toml";
  const Result r = RunWingman("train --config " + quick +
                              " --stage bait-straight --set schedule.basic_straight_steps=3000 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("bait-straight: done"), std::string::npos) << r.output;
  const Result fly = RunWingman("simulate --scenario 1v1 --red bait:" + (out / "model.pt").string() +
                                " --blue straight --time-limit 30 --out " + (out / "sim").string());
  EXPECT_EQ(fly.code, 0) << fly.output;
  const Result wrong =
      RunWingman("simulate --red pursuit:" + (out / "model.pt").string() + " --out " + (out / "sim").string());
  EXPECT_NE(wrong.code, 0);
  EXPECT_NE(wrong.output.find("holds a bait policy"), std::string::npos) << wrong.output;
  fs::remove_all(out);
}
#endif

#ifdef WINGMAN_WITH_TORCH
// schedule.multi_roles = none flies no bait: a --bait that names no file is no error there
TEST(TrainCommand, AMultiUavTurnWithoutRolesNeedsNoBait) {
  const fs::path out = TempDir("train_no_roles");
  const std::string paper = std::string(WINGMAN_SOURCE_DIR) + "/configs/paper.toml";
  const std::string pursuit = std::string(WINGMAN_SOURCE_DIR) + "/models/team-pursuit.pt";
  const Result r = RunWingman(
      "train --config " + paper + " --stage multi-pursuit --pursuit " + pursuit +
      " --bait /nonexistent.pt --set schedule.multi_roles=none --set schedule.multi_steps=1200 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("--bait /nonexistent.pt: not flown (schedule.multi_roles = none)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("multi-pursuit: done"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "model.pt"));
  fs::remove_all(out);
}
#endif

TEST(Simulate, HelpListsTheOptions) {
  const Result r = RunWingman("simulate --help");
  EXPECT_EQ(r.code, 0);
  for (const char* opt : {"--scenario", "--red", "--blue", "--seed", "--time-limit", "--out", "--set", "--config"})
    EXPECT_NE(r.output.find(opt), std::string::npos) << opt;
}

}  // namespace
