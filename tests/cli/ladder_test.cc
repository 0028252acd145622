#include "cli/ladder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_support.h"
#include "cli/errors.h"
#include "cli/eval.h"

namespace wingman::cli {
namespace {

namespace fs = std::filesystem;
using testing::RunWingman;
using testing::Slurp;
using testing::TempDir;

LadderOptions Small(const fs::path& out, int jobs = 1) {
  LadderOptions o;
  o.policies = {"matrix", "straight", "orbit=circle"};
  o.scenarios = {"1v1"};
  o.time_limits_s = {60.0, 120.0};
  o.episodes = 4;
  o.seed = 7001;
  o.bootstrap = 100;
  o.jobs = jobs;
  o.out = out;
  return o;
}

std::string ErrorOf(const std::vector<std::string>& entries) {
  try {
    ParseLadderPolicies(entries);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Ladder, PolicyListsAreCheckedWithOneClearLine) {
  const std::vector<LadderPolicy> p = ParseLadderPolicies({"matrix", "fast=straight", "circle"});
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[1].name, "fast");
  EXPECT_EQ(p[1].spec, "straight");
  EXPECT_EQ(p[2].name, "circle");
  EXPECT_NE(ErrorOf({}).find("expected at least two policies"), std::string::npos);
  EXPECT_NE(ErrorOf({"matrix"}).find("expected at least two policies"), std::string::npos);
  EXPECT_NE(ErrorOf({"matrix", "a=straight", "a=circle"}).find("the name a is used twice"), std::string::npos);
  EXPECT_NE(ErrorOf({"matrix", "straight", "straight"}).find("the name straight is used twice"), std::string::npos);
  EXPECT_NE(ErrorOf({"matrix", "=straight"}).find("expected SPEC or NAME=SPEC"), std::string::npos);
  EXPECT_NE(ErrorOf({"matrix", "x="}).find("expected SPEC or NAME=SPEC"), std::string::npos);
  EXPECT_NE(ErrorOf({"matrix", "sprial"}).find("unknown policy 'sprial' for --policy"), std::string::npos);
  EXPECT_NE(ErrorOf({"straight", "circle"}).find("add --policy matrix"), std::string::npos);
}

TEST(Ladder, FliesEveryPairingOnBothSidesAndAnchorsTheMatrixGame) {
  const fs::path out = TempDir("ladder");
  ASSERT_EQ(Ladder(Small(out)), 0);
  for (const char* f : {"ladder.json", "ladder.md", "ladder.html", "heatmap.png", "pairings.json", "config.toml"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const nlohmann::json j = nlohmann::json::parse(Slurp(out / "ladder.json"));
  ASSERT_EQ(j["cells"].size(), 2u);
  ASSERT_EQ(j["cells"][0]["results"].size(), 6u);  // 3 x 2 ordered pairings
  EXPECT_EQ(j["pooled"]["ratings"][0]["name"], "matrix");
  EXPECT_EQ(j["pooled"]["ratings"][0]["rating"], 1000.0);
  // red and blue are the right way round: the pairing's cell is eval's of the same specs
  EvalOptions e;
  e.scenarios = {"1v1"};
  e.time_limits_s = {60.0, 120.0};
  e.red = "circle";
  e.blue = "matrix";
  e.episodes = 4;
  e.seed = 7001;
  e.jobs = 1;
  e.progress = false;
  const std::vector<EvalRow> rows = Evaluate(e, config::Settings{});
  bool found = false;
  for (const auto& r : j["cells"][1]["results"]) {
    if (r["red"] != "orbit" || r["blue"] != "matrix") continue;
    found = true;
    EXPECT_EQ(r["win"], rows[1].win);
    EXPECT_EQ(r["standoff"], rows[1].standoff);
    EXPECT_EQ(r["lose"], rows[1].lose);
  }
  EXPECT_TRUE(found);
  EXPECT_NE(Slurp(out / "ladder.md").find("| orbit | `circle` |"), std::string::npos);
  fs::remove_all(out);
}

TEST(Ladder, TheSameFilesAtOneAndTwoJobs) {
  const fs::path one = TempDir("ladder_j1"), two = TempDir("ladder_j2");
  ASSERT_EQ(Ladder(Small(one, 1)), 0);
  ASSERT_EQ(Ladder(Small(two, 2)), 0);
  for (const char* f : {"ladder.json", "ladder.md", "pairings.json"}) EXPECT_EQ(Slurp(one / f), Slurp(two / f)) << f;
  fs::remove_all(one);
  fs::remove_all(two);
}

TEST(Ladder, ResumeFliesOnlyWhatIsMissingAndRefusesAnotherLadder) {
  const fs::path full = TempDir("ladder_full"), cut = TempDir("ladder_cut");
  ASSERT_EQ(Ladder(Small(full)), 0);
  ASSERT_EQ(Ladder(Small(cut)), 0);
  // an interrupted ladder: two pairings never finished
  nlohmann::json state = nlohmann::json::parse(Slurp(cut / "pairings.json"));
  state["pairings"].erase(state["pairings"].begin() + 1, state["pairings"].begin() + 3);
  std::ofstream(cut / "pairings.json") << state.dump(1) << "\n";
  fs::remove(cut / "ladder.json");
  LadderOptions again = Small(cut);
  again.resume = true;
  ASSERT_EQ(Ladder(again), 0);
  EXPECT_EQ(Slurp(cut / "ladder.json"), Slurp(full / "ladder.json"));
  EXPECT_EQ(Slurp(cut / "pairings.json"), Slurp(full / "pairings.json"));
  // a rerun without --resume is refused; so is resuming with other episodes
  try {
    Ladder(Small(cut));
    FAIL() << "a rerun replaced a finished ladder";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("holds a finished ladder"), std::string::npos) << e.what();
  }
  LadderOptions other = again;
  other.episodes = 5;
  try {
    Ladder(other);
    FAIL() << "resumed another ladder";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("flies other policies, cells, episodes, seed or settings"), std::string::npos);
  }
  EXPECT_EQ(Slurp(cut / "ladder.json"), Slurp(full / "ladder.json"));  // nothing lost
  // a finished pairing is not flown again: a tally edited in the progress file stays
  state = nlohmann::json::parse(Slurp(cut / "pairings.json"));
  state["pairings"][0]["cells"][0] = {1, 2, 1};
  state["pairings"].erase(state["pairings"].begin() + 1);
  std::ofstream(cut / "pairings.json") << state.dump(1) << "\n";
  ASSERT_EQ(Ladder(again), 0);
  EXPECT_EQ(nlohmann::json::parse(Slurp(cut / "pairings.json"))["pairings"][0]["cells"][0], nlohmann::json({1, 2, 1}));
  fs::remove_all(full);
  fs::remove_all(cut);
}

TEST(Ladder, BadArgumentsAreOneErrorLineAndWriteNothing) {
  const fs::path out = TempDir("ladder_bad");
  struct Case {
    std::string args, expected;
  };
  for (const Case& c : std::vector<Case>{
           {"ladder --policy matrix", "expected at least two policies"},
           {"ladder --policy matrix --policy a=straight --policy a=circle", "the name a is used twice"},
           {"ladder --policy straight --policy circle", "add --policy matrix"},
           {"ladder --policy matrix --policy straight --bootstrap 10", "--bootstrap 10: expected 100 to 100000"},
           {"ladder --policy matrix --policy straight --scenarios 1v1,1v1", "1v1 is listed twice"},
           {"ladder --policy matrix --policy pursuit:/nonexistent.pt", "/nonexistent.pt"},
       }) {
    const testing::Result r = RunWingman(c.args + " --out " + out.string(), "timeout -s KILL 30 ");
    EXPECT_NE(r.code, 0) << c.args;
    EXPECT_EQ(testing::CountLines(r.output), 1) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(out));
}

#ifdef WINGMAN_WITH_TORCH
// A ladder rates the files its specs flew: resumed after one of them changed, its
// finished pairings would rate another policy under the same name.
TEST(Ladder, ResumeRefusesAModelFileThatChanged) {
  const fs::path out = TempDir("ladder_model"), dir = TempDir("ladder_model_files");
  fs::create_directories(dir);
  const fs::path model = dir / "pursuer.pt";
  fs::copy_file(WINGMAN_SOURCE_DIR "/models/pursuit.pt", model);
  LadderOptions o = Small(out);
  o.policies = {"matrix", "straight", "pursuer=pursuit:" + model.string()};
  o.time_limits_s = {30.0};
  o.episodes = 2;
  ASSERT_EQ(Ladder(o), 0);
  const nlohmann::json state = nlohmann::json::parse(Slurp(out / "pairings.json"));
  EXPECT_TRUE(state["identity"]["models"]["pursuer"].contains(model.string())) << state["identity"].dump();
  fs::remove(out / "ladder.json");
  LadderOptions again = o;
  again.resume = true;
  ASSERT_EQ(Ladder(again), 0);  // the same file: resumes
  fs::copy_file(WINGMAN_SOURCE_DIR "/models/pursuit-basic.pt", model, fs::copy_options::overwrite_existing);
  try {
    Ladder(again);
    FAIL() << "resumed with a changed model";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("policy pursuer's model " + model.string() + " changed"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(fs::exists(out / "ladder.json"));  // nothing lost
  fs::remove_all(out);
  fs::remove_all(dir);
}
#endif

}  // namespace
}  // namespace wingman::cli
