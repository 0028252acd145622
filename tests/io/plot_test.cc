#include "io/plot.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace wingman::io {
namespace {

namespace fs = std::filesystem;

// red0 chases blue0 and intercepts it at t = 2 s; 0.5 s frames, 1 s decisions.
sim::Recording ChaseRecording(bool with_series) {
  sim::Recording recording;
  recording.scenario = "1v1";
  recording.seed = 3;
  recording.outcome = sim::Outcome::kWin;
  recording.duration_s = 3.0;
  recording.uavs = {{"red0", sim::Team::kRed}, {"blue0", sim::Team::kBlue}};
  for (int k = 0; k <= 6; ++k) {
    const double t = 0.5 * k;
    sim::Frame frame;
    frame.t_s = t;
    frame.decision = k % 2 == 0;
    const double blue_t = t < 2.0 ? t : 2.0;
    frame.states = {{.x_m = 200.0 * t, .y_m = 50.0 * t * t, .z_m = 7000.0 + 20.0 * t},
                    {.x_m = 1000.0 + 100.0 * blue_t, .y_m = 300.0, .z_m = 7100.0}};
    frame.controls = {{}, {}};
    frame.alive = {1, static_cast<std::uint8_t>(t < 2.0 ? 1 : 0)};
    recording.frames.push_back(frame);
    if (with_series && frame.decision) recording.series_values.push_back({0.1 * t, -0.2 * t});
  }
  if (with_series) recording.series_names = {"red0 reward", "blue0 reward"};
  recording.events = {{.t_s = 2.0, .kind = sim::EventKind::kInterception, .by = 0, .target = 1}};
  return recording;
}

bool GnuplotOnPath() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (!dir.empty() && ::access((fs::path(dir) / "gnuplot").c_str(), X_OK) == 0) return true;
  }
  return false;
}

// Replaces PATH for one test and restores it.
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& value) {
    if (const char* old = std::getenv("PATH")) old_ = old;
    ::setenv("PATH", value.c_str(), 1);
  }
  ~ScopedPath() {
    if (old_) {
      ::setenv("PATH", old_->c_str(), 1);
    } else {
      ::unsetenv("PATH");
    }
  }
  ScopedPath(const ScopedPath&) = delete;
  ScopedPath& operator=(const ScopedPath&) = delete;

 private:
  std::optional<std::string> old_;
};

class PlotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("wingman-plot-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string Read(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  // Width and height from a PNG's IHDR chunk.
  static std::pair<unsigned, unsigned> PngSize(const std::string& png) {
    auto be32 = [&](std::size_t at) {
      unsigned v = 0;
      for (std::size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(png[at + i]);
      return v;
    };
    return {be32(16), be32(20)};
  }
  static void ExpectPng(const std::string& bytes) {
    ASSERT_GT(bytes.size(), 24u);
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  }

  fs::path dir_;
};

TEST_F(PlotTest, TracksWithoutSeriesAreOnePanel) {
  if (!GnuplotOnPath()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path png = dir_ / "tracks.png";
  PlotTracks3d(ChaseRecording(false), png);
  const std::string bytes = Read(png);
  ExpectPng(bytes);
  EXPECT_EQ(PngSize(bytes), std::make_pair(1000u, 800u));
}

TEST_F(PlotTest, SeriesAddASecondPanelBelow) {
  if (!GnuplotOnPath()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path png = dir_ / "tracks.png";
  PlotTracks3d(ChaseRecording(true), png);
  const std::string bytes = Read(png);
  ExpectPng(bytes);
  EXPECT_EQ(PngSize(bytes), std::make_pair(1000u, 1150u));
}

TEST_F(PlotTest, ReplacesAnExistingFileAndLeavesNothingElse) {
  if (!GnuplotOnPath()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path png = dir_ / "tracks.png";
  std::ofstream(png) << "old contents";
  PlotTracks3d(ChaseRecording(false), png);
  ExpectPng(Read(png));
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST_F(PlotTest, SeriesPlotWritesAPng) {
  if (!GnuplotOnPath()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path png = dir_ / "reward.png";
  PlotSeries(png, "Training reward", "episode", "mean reward", {"red0", "empty", "it's red1"},
             {{{0.0, -1.0}, {1.0, 0.0}, {2.0, 0.5}}, {}, {{0.0, 0.0}, {2.0, 1.0}}});
  const std::string bytes = Read(png);
  ExpectPng(bytes);
  EXPECT_EQ(PngSize(bytes), std::make_pair(1000u, 600u));
}

TEST_F(PlotTest, HeatmapWritesAPngWithBlankCells) {
  if (!GnuplotOnPath()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path png = dir_ / "heatmap.png";
  const double blank = std::nan("");
  PlotHeatmap(png, "Red's mean score", "red", "blue", {"a", "it's b", "c"}, {"a", "it's b", "c"},
              {{blank, 0.9, 1.0}, {0.1, blank, 0.5}, {0.0, 0.5, blank}});
  const std::string bytes = Read(png);
  ExpectPng(bytes);
  EXPECT_EQ(PngSize(bytes), std::make_pair(700u, 500u));  // the smallest size, for three rows
}

TEST_F(PlotTest, MissingGnuplotIsAClearError) {
  const fs::path png = dir_ / "tracks.png";
  const ScopedPath no_gnuplot((dir_ / "empty_bin").string());
  try {
    PlotTracks3d(ChaseRecording(false), png);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("gnuplot not found"), std::string::npos) << what;
    EXPECT_NE(what.find(png.string()), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(png));
}

TEST_F(PlotTest, FailingGnuplotReportsItsLastErrorLine) {
  const fs::path bin = dir_ / "bin";
  fs::create_directories(bin);
  const fs::path fake = bin / "gnuplot";
  std::ofstream(fake) << "#!/bin/sh\necho 'line 7: undefined variable: oops' >&2\nexit 1\n";
  fs::permissions(fake, fs::perms::owner_all);
  const fs::path png = dir_ / "series.png";
  const ScopedPath fake_gnuplot(bin.string());
  try {
    PlotSeries(png, "t", "x", "y", {"a"}, {{{0.0, 1.0}}});
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("gnuplot failed (exit status 1)"), std::string::npos) << what;
    EXPECT_NE(what.find("line 7: undefined variable: oops"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(png));
}

TEST_F(PlotTest, EmptyRecordingIsRejected) {
  EXPECT_THROW(PlotTracks3d(sim::Recording{}, dir_ / "none.png"), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir_ / "none.png"));
}

}  // namespace
}  // namespace wingman::io
