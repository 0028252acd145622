#include "rl/stage_files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace wingman::rl {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wingman_stage_files_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

const std::string kHeader = std::string(kMetricsHeader) + "\n";

TEST(StageFiles, DigestIsStableAndSensitive) {
  EXPECT_EQ(Digest(""), "cbf29ce484222325");  // FNV-1a 64 offset basis: the same on every build
  EXPECT_EQ(Digest("a"), "af63dc4c8601ec8c");
  EXPECT_NE(Digest("learner.seed = 1\n"), Digest("learner.seed = 2\n"));
}

TEST(StageFiles, MetricsAreCutBackToTheCheckpointAndAHalfRowIsDropped) {
  const fs::path d = TempDir("truncate");
  Write(d / "metrics.csv", kHeader + "10,1,0,1.0,win,0.1,0.0,1.0\n20,2,1,2.0,lose,0.1,0.0,2.0\n30,3,0,3.0,win,0.1,0.0,3");
  TruncateMetrics(d / "metrics.csv", 1);
  EXPECT_EQ(Slurp(d / "metrics.csv"), kHeader + "10,1,0,1.0,win,0.1,0.0,1.0\n");
  TruncateMetrics(d / "metrics.csv", 0);
  EXPECT_EQ(Slurp(d / "metrics.csv"), kHeader);
  // killed before the header was on disk: empty or cut, and nothing to keep
  for (const std::string& cut : {std::string(), kHeader.substr(0, 9)}) {
    Write(d / "metrics.csv", cut);
    TruncateMetrics(d / "metrics.csv", 0);
    EXPECT_EQ(Slurp(d / "metrics.csv"), kHeader);
  }
  Write(d / "metrics.csv", "");
  EXPECT_THROW(TruncateMetrics(d / "metrics.csv", 1), std::runtime_error);
  fs::remove_all(d);
}

TEST(StageFiles, MetricsWithFewerRowsThanTheCheckpointOrAnotherHeaderAreRefused) {
  const fs::path d = TempDir("refuse");
  Write(d / "metrics.csv", kHeader + "10,1,0,1.0,win,0.1,0.0,1.0\n20,2,1,2.0,lose,0.1,0.0,2");  // one whole row
  EXPECT_THROW(TruncateMetrics(d / "metrics.csv", 2), std::runtime_error);
  Write(d / "other.csv", "a,b,c\n1,2,3\n");
  EXPECT_THROW(TruncateMetrics(d / "other.csv", 1), std::runtime_error);
  EXPECT_THROW(TruncateMetrics(d / "missing.csv", 0), std::runtime_error);
  fs::remove_all(d);
}

TEST(StageFiles, AKillBetweenTheSwapsRenamesPutsTheOldCheckpointBack) {
  const fs::path d = TempDir("recover");
  Write(d / "checkpoint.old" / "state.json", "{}");
  Write(d / "checkpoint.tmp" / "online.pt", "partial");
  EXPECT_EQ(RecoverCheckpoint(d), d / "checkpoint");
  EXPECT_TRUE(fs::exists(d / "checkpoint" / "state.json"));
  EXPECT_FALSE(fs::exists(d / "checkpoint.old"));
  // with a checkpoint in place, a leftover old one is left alone
  Write(d / "checkpoint.old" / "state.json", "{\"old\": 1}");
  RecoverCheckpoint(d);
  EXPECT_EQ(Slurp(d / "checkpoint" / "state.json"), "{}");
  fs::remove_all(d);
}

}  // namespace
}  // namespace wingman::rl
