// `wingman model init` (cli/train.h, InitModel): seeded random weights with their
// provenance, never over an existing file without --force, and one-line errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli/cli_support.h"

namespace wingman::testing {
namespace {

namespace fs = std::filesystem;

TEST(ModelInit, WritesSeededRandomWeightsWithTheirProvenanceAndKeepsAnExistingFile) {
  const fs::path dir = TempDir("model_init");
  const std::string quick = " --config " + std::string(WINGMAN_SOURCE_DIR) + "/configs/quick.toml";
  const fs::path a = dir / "a.pt", b = dir / "b.pt", c = dir / "c.pt";
  ASSERT_EQ(RunWingman("model init" + quick + " --seed 4 --out " + a.string()).code, 0);
  ASSERT_EQ(RunWingman("model init" + quick + " --seed 4 --out " + b.string()).code, 0);
  ASSERT_EQ(RunWingman("model init" + quick + " --seed 5 --out " + c.string()).code, 0);
  EXPECT_EQ(Slurp(a), Slurp(b));  // the seed decides the weights
  EXPECT_NE(Slurp(a), Slurp(c));
  const Result info = RunWingman("model info " + a.string());
  EXPECT_NE(info.output.find("hidden 64,64"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("stage init"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("seed 4"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("0 updates"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("from random weights"), std::string::npos) << info.output;

  const Result exists = RunWingman("model init" + quick + " --seed 5 --out " + a.string());
  EXPECT_EQ(exists.code, 2);
  EXPECT_EQ(CountLines(exists.output), 1) << exists.output;
  EXPECT_NE(exists.output.find(a.string() + ": exists (a model file is not overwritten"), std::string::npos)
      << exists.output;
  EXPECT_EQ(Slurp(a), Slurp(b));
  EXPECT_EQ(RunWingman("model init" + quick + " --seed 5 --force --out " + a.string()).code, 0);
  EXPECT_EQ(Slurp(a), Slurp(c));

  const Result role = RunWingman("model init --role evader --out " + (dir / "d.pt").string());
  EXPECT_EQ(role.code, 2);
  EXPECT_NE(role.output.find("--role: unknown role 'evader'"), std::string::npos) << role.output;
  EXPECT_FALSE(fs::exists(dir / "d.pt"));
  EXPECT_EQ(RunWingman("model init --set learner.hidden=0 --out " + (dir / "e.pt").string()).code, 1);
  EXPECT_FALSE(fs::exists(dir / "e.pt"));
}

}  // namespace
}  // namespace wingman::testing
