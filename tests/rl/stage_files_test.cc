#include "rl/stage_files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "rl/model_file.h"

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
  Write(d / "metrics.csv",
        kHeader + "10,1,0,1.0,win,0.1,0.0,1.0\n20,2,1,2.0,lose,0.1,0.0,2.0\n30,3,0,3.0,win,0.1,0.0,3");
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

TEST(StageFiles, MetricsWrittenAreReadBackAndAResumeAppends) {
  const fs::path csv = TempDir("metrics_rw") / "metrics.csv";
  {
    MetricsWriter w(csv, false);
    w.Write({120, 3, 12.5, sim::Outcome::kWin, 0.25}, 1, 0.5, 10.0);
    w.Flush();
  }
  {
    MetricsWriter w(csv, true);
    w.Write({240, 1, -4.0, sim::Outcome::kLose, 0.5}, 2, 0.25, 20.0);
  }
  EXPECT_EQ(Slurp(csv),
            kHeader + "120,1,3,12.5000,win,0.25000,0.500000,10.00\n240,2,1,-4.0000,lose,0.50000,0.250000,20.00\n");
  const std::vector<EpisodePoint> points = ReadMetrics(csv);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].step, 120.0);
  EXPECT_TRUE(points[0].won);
  EXPECT_EQ(points[1].reward, -4.0);
  EXPECT_EQ(points[1].wall_s, 20.0);
  EXPECT_FALSE(points[1].won);
  const auto curve = MovingAverage(points, false, 2);
  EXPECT_EQ(curve[1], std::make_pair(240.0, 4.25));
}

TEST(StageFiles, ReadMetricsRefusesAnotherFileOrABrokenRow) {
  const fs::path dir = TempDir("metrics_bad");
  Write(dir / "other.csv", "a,b,c\n1,2,3\n");
  EXPECT_THROW(ReadMetrics(dir / "other.csv"), std::runtime_error);
  Write(dir / "broken.csv", kHeader + "1,1,0,2.0,win,0.1,0.0,1.0\n1,2,0,x,win\n");
  try {
    ReadMetrics(dir / "broken.csv");
    FAIL() << "a broken row was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.csv:3: expected 8 fields"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadMetrics(dir / "missing.csv"), std::runtime_error);
}

TEST(StageFiles, SnapshotsFallDueEveryPeriodAndAreRecordedOnceWritten) {
  const fs::path d = TempDir("snapshots");
  SnapshotLog log(d, 1000, 0, false);
  EXPECT_FALSE(log.Due(999));
  EXPECT_TRUE(log.Due(1000));
  std::vector<fs::path> saved;
  auto save = [&](const fs::path& f) {
    std::ofstream(f) << "weights";
    saved.push_back(f);
  };
  log.Take(1003, 10, 1.5, save);
  EXPECT_FALSE(log.Due(1999));  // the next period, not 1003 + 1000
  EXPECT_TRUE(log.Due(2000));
  log.Take(2001, 20, 3.25, save);
  EXPECT_EQ(log.last(), 2001);
  const std::vector<SnapshotRow> rows = ReadSnapshots(d / "snapshots.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].env_steps, 2001);
  EXPECT_EQ(rows[1].updates, 20);
  EXPECT_DOUBLE_EQ(rows[1].wall_s, 3.25);
  EXPECT_EQ(rows[0].file, d / "snapshots" / "model-1003.pt");
  EXPECT_EQ(saved, (std::vector<fs::path>{rows[0].file, rows[1].file}));
  EXPECT_TRUE(fs::exists(rows[1].file));
}

TEST(StageFiles, AResumedStageKeepsTheSnapshotsUpToItsCheckpoint) {
  const fs::path d = TempDir("snapshots_resume");
  {
    SnapshotLog log(d, 100, 0, false);
    for (std::int64_t steps : {100, 200, 300})
      log.Take(steps, steps / 10, 0.1 * static_cast<double>(steps), [](const fs::path& f) { std::ofstream(f) << "w"; });
  }
  SnapshotLog resumed(d, 100, 250, true);  // the checkpoint was at 250 steps
  EXPECT_EQ(resumed.last(), 200);
  EXPECT_FALSE(resumed.Due(299));
  EXPECT_TRUE(resumed.Due(300));
  EXPECT_EQ(ReadSnapshots(d / "snapshots.csv").size(), 2u);
  SnapshotLog fresh(d, 100, 0, false);  // a fresh stage starts its list again
  EXPECT_TRUE(ReadSnapshots(d / "snapshots.csv").empty());
  SnapshotLog off(d, 0, 0, false);
  EXPECT_FALSE(off.Due(1000000));
}

TEST(StageFiles, ReadSnapshotsRefusesAnotherFileOrABrokenRow) {
  const fs::path d = TempDir("snapshots_bad");
  EXPECT_THROW(ReadSnapshots(d / "missing.csv"), std::runtime_error);
  std::ofstream(d / "other.csv") << "step,episode\n";
  EXPECT_THROW(ReadSnapshots(d / "other.csv"), std::runtime_error);
  for (const char* row :
       {"10,1,0.5", "10,1,0.5,f.pt,x", "-1,1,0.5,f.pt", "10,1,nan,f.pt", "10x,1,0.5,f.pt", "10,1,0.5,"}) {
    std::ofstream(d / "bad.csv") << "env_steps,updates,wall_s,file\n" << row << "\n";
    try {
      ReadSnapshots(d / "bad.csv");
      ADD_FAILURE() << "accepted " << row;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("bad.csv:2"), std::string::npos) << e.what();
    }
  }
}

// A checkpoint of pursuit-straight at 100 env steps and 7 updates, written under `digest`.
void WritePursuitCheckpoint(const fs::path& out, const std::string& digest, const std::string& settings_toml) {
  WriteCheckpoint(
      out, [](const fs::path& dir) { Write(dir / "weights", "w"); },
      R"({"stage": "pursuit-straight", "hidden": "64,64", "settings_digest": ")" + digest +
          R"(", "updates": 7, "env_steps": 100, "episodes": 0, "wall_s": 1.5})",
      settings_toml);
}

TEST(StageFiles, ResumeNamesAnotherStagesCheckpointAndLoadsAMatchingOne) {
  const fs::path out = TempDir("resume");
  WritePursuitCheckpoint(out, "d", "");
  int loads = 0;
  const auto load = [&](const fs::path& dir, std::int64_t updates) {
    EXPECT_TRUE(fs::exists(dir / "weights"));
    EXPECT_EQ(updates, 7);
    ++loads;
  };
  try {
    Resume(out, "bait-straight", 1000, "d", "64,64", load);
    FAIL() << "resumed another stage's checkpoint";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("is of stage 'pursuit-straight', not 'bait-straight'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(Resume(out, "pursuit-straight", 1000, "other", "64,64", load), ModelError);
  EXPECT_EQ(loads, 0);
  const ResumePoint p = Resume(out, "pursuit-straight", 1000, "d", "64,64", load);
  EXPECT_TRUE(p.resumed);
  EXPECT_EQ(p.env_steps, 100);
  EXPECT_EQ(loads, 1);
}

TEST(StageFiles, ACheckpointOfAnotherBuildResumesWhenItsSettingsReadTheSameHere) {
  const fs::path out = TempDir("resume_reread");
  WritePursuitCheckpoint(out, "older", "the settings as the older build wrote them");
  int loads = 0;
  const auto load = [&](const fs::path&, std::int64_t) { ++loads; };
  std::string seen;
  // the digest of the checkpoint's settings as this build reads them
  const auto same = [&](const std::string& toml) {
    seen = toml;
    return std::string("now");
  };
  const auto other = [](const std::string&) { return std::string("something else"); };
  const auto unreadable = [](const std::string&) -> std::string { throw std::invalid_argument("an unknown key"); };
  EXPECT_THROW(Resume(out, "pursuit-straight", 1000, "now", "64,64", load, other), ModelError);
  EXPECT_THROW(Resume(out, "pursuit-straight", 1000, "now", "64,64", load, unreadable), ModelError);
  EXPECT_THROW(Resume(out, "pursuit-straight", 1000, "now", "64,64", load), ModelError);
  EXPECT_EQ(loads, 0);
  EXPECT_TRUE(Resume(out, "pursuit-straight", 1000, "now", "64,64", load, same).resumed);
  EXPECT_EQ(seen, "the settings as the older build wrote them");
  EXPECT_EQ(loads, 1);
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
