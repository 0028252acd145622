// The commands claim their --out folder (cli/output_folder.h, io/run_folder.h):
// refusals are one line with exit 2, --force moves the earlier run aside, and
// --help says what the flags and exit codes do. (Trainings: tests/scripts/run_folders.sh.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/cli_support.h"

namespace wingman::testing {
namespace {

namespace fs = std::filesystem;

const std::string kSimulate = "simulate --scenario 1v1 --time-limit 5 --out ";
const std::string kEval = "eval --scenarios 1v1 --time-limits 5 --episodes 2 --red straight --blue straight --out ";

TEST(OutputFolder, AnotherCommandsFolderIsRefusedInOneLineUnlessForced) {
  const fs::path out = TempDir("output_other");
  ASSERT_EQ(RunWingman(kSimulate + out.string()).code, 0);
  const std::string summary = Slurp(out / "summary.json");
  const Result refused = RunWingman(kEval + out.string());
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_EQ(CountLines(refused.output), 1) << refused.output;
  EXPECT_NE(refused.output.find("wingman eval: error: " + out.string() +
                                " holds the output of another command, "
                                "`wingman simulate"),
            std::string::npos)
      << refused.output;
  EXPECT_NE(refused.output.find("--force"), std::string::npos) << refused.output;
  EXPECT_EQ(Slurp(out / "summary.json"), summary);
  EXPECT_FALSE(fs::exists(out / "winrates.json"));

  const Result forced = RunWingman(kEval + out.string() + " --force");
  ASSERT_EQ(forced.code, 0) << forced.output;
  EXPECT_NE(forced.output.find("eval: --force: moved the earlier run's files in " + out.string() + " aside to " +
                               out.string() + ".old-"),
            std::string::npos)
      << forced.output;
  EXPECT_TRUE(fs::exists(out / "winrates.json"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));  // the simulate's, moved with the rest
  const auto manifest = nlohmann::json::parse(Slurp(out / "wingman-run.json"));
  EXPECT_EQ(manifest["command"], "eval");
  EXPECT_EQ(manifest["outcome"], "finished");
  for (const auto& entry : fs::directory_iterator(out.parent_path())) {
    if (entry.path().filename().string().rfind(out.filename().string() + ".old-", 0) != 0) continue;
    EXPECT_EQ(Slurp(entry.path() / "summary.json"), summary);
    fs::remove_all(entry.path());
  }
  fs::remove_all(out);
}

TEST(OutputFolder, ARerunOfTheSameCommandReplacesItsOutput) {
  const fs::path out = TempDir("output_rerun");
  ASSERT_EQ(RunWingman(kSimulate + out.string()).code, 0);
  const Result again = RunWingman(kSimulate + out.string() + " --seed 8");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("simulate: replacing the 6 file(s) of the earlier simulate in " + out.string()),
            std::string::npos)
      << again.output;
  EXPECT_EQ(nlohmann::json::parse(Slurp(out / "summary.json"))["seed"], 8);
  fs::remove_all(out);
}

TEST(OutputFolder, AFolderOfTheUsersFilesIsNeverWrittenInto) {
  const fs::path out = TempDir("output_users");
  fs::create_directories(out);
  std::ofstream(out / "notes.txt") << "mine";
  for (const std::string& args : {kSimulate, kEval}) {
    for (const char* force : {"", " --force"}) {
      const Result r = RunWingman(args + out.string() + force);
      EXPECT_EQ(r.code, 2) << args << force << ": " << r.output;
      EXPECT_EQ(CountLines(r.output), 1) << r.output;
      EXPECT_NE(r.output.find("that no Wingman run recorded"), std::string::npos) << r.output;
    }
  }
  int entries = 0;
  for (const auto& entry : fs::directory_iterator(out)) entries += entry.path().filename() == "notes.txt" ? 1 : 100;
  EXPECT_EQ(entries, 1);
  fs::remove_all(out);
}

TEST(OutputFolder, HelpNamesForceAndTheExitCodes) {
  for (const char* command : {"simulate", "eval"}) {
    const Result r = RunWingman(std::string(command) + " --help");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.output.find("--force"), std::string::npos) << command;
  }
  const Result top = RunWingman("--help");
  EXPECT_NE(top.output.find("75 the output folder is in use by another run"), std::string::npos) << top.output;
  EXPECT_NE(top.output.find("143 SIGTERM"), std::string::npos) << top.output;
}

}  // namespace
}  // namespace wingman::testing
