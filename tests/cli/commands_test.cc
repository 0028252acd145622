// The commands main() runs, each declared in its own file (cli/command.h):
// main.cc, config_command.cc and model_command.cc, end to end.
#include <gtest/gtest.h>

#include <string>

#include "cli_support.h"

namespace wingman::testing {
namespace {

TEST(Commands, AnUnknownCommandNamesEveryCommandThatExists) {
  const Result r = RunWingman("fly");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("unknown command 'fly': expected one of simulate, eval, ladder, config, model"),
            std::string::npos)
      << r.output;
}

TEST(Commands, ConfigPrintsTheSettingsWithTheOverridesAndRefusesAnUnknownKey) {
  const Result r = RunWingman("config --set learner.deterministic=true");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("deterministic = true"), std::string::npos) << r.output;
  const Result bad = RunWingman("config --set learner.determinstic=true");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.output.find("learner.determinstic"), std::string::npos) << bad.output;
}

TEST(Commands, ModelInfoNamesTheShippedTeamsChainAndAMissingFile) {
  const Result r = RunWingman("model info " WINGMAN_SOURCE_DIR "/models/team.pt");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("weights digest"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("stage teacher"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("from random weights"), std::string::npos) << r.output;
  const Result missing = RunWingman("model info /nonexistent/model.pt");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.output.find("/nonexistent/model.pt"), std::string::npos) << missing.output;
  EXPECT_EQ(RunWingman("model").code, 2);  // a subcommand is required
}

#ifdef WINGMAN_WITH_TORCH
TEST(Commands, ModelInitWritesSeededRandomWeights) {
  const std::filesystem::path dir = TempDir("model_init");
  const std::string out = (dir / "a.pt").string();
  ASSERT_EQ(RunWingman("model init --config " WINGMAN_SOURCE_DIR "/configs/quick.toml --seed 3 --out " + out).code, 0);
  const Result info = RunWingman("model info " + out);
  EXPECT_NE(info.output.find("stage init"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("seed 3"), std::string::npos) << info.output;
  EXPECT_NE(RunWingman("model init --config " WINGMAN_SOURCE_DIR "/configs/quick.toml --out " + out).code, 0)
      << "an existing file is replaced only with --force";
  std::filesystem::remove_all(dir);
}
#endif

}  // namespace
}  // namespace wingman::testing
