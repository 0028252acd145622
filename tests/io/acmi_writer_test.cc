#include "io/acmi_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace wingman::io {
namespace {

// red0 flies north from the origin; blue0 is removed at t = 1.5 s (frames every
// 0.5 s, decisions every 1 s) and keeps its last state afterwards.
sim::Recording TwoUavRecording() {
  sim::Recording recording;
  recording.scenario = "1v1";
  recording.seed = 42;
  recording.uavs = {{"red0", sim::Team::kRed}, {"blue0", sim::Team::kBlue}};
  for (int k = 0; k <= 6; ++k) {
    const double t = 0.5 * k;
    sim::Frame frame;
    frame.t_s = t;
    frame.decision = k % 2 == 0;
    frame.states = {{.x_m = 0.0,
                     .y_m = 1000.0 * t,
                     .z_m = 7000.0,
                     .v_mps = 200.0,
                     .gamma_rad = 10.0 * std::numbers::pi / 180.0,
                     .psi_rad = -std::numbers::pi / 2},
                    {.x_m = 2000.0, .y_m = 500.0, .z_m = 6500.0, .v_mps = 180.0}};
    frame.controls = {{.nx = 0.5, .nz = 2.0, .phi_rad = 30.0 * std::numbers::pi / 180.0}, {}};
    frame.alive = {1, static_cast<std::uint8_t>(t < 1.5 ? 1 : 0)};
    recording.frames.push_back(frame);
  }
  recording.events = {{.t_s = 1.5, .kind = sim::EventKind::kInterception, .by = 0, .target = 1}};
  return recording;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A line with the time of the `#t` frame it belongs to.
struct TimedLine {
  double t_s;
  std::string text;
};

std::vector<TimedLine> TimedLines(const std::string& acmi) {
  std::vector<TimedLine> out;
  double t = -1.0;
  for (const std::string& line : Lines(acmi)) {
    if (!line.empty() && line[0] == '#') {
      t = std::stod(line.substr(1));
    } else {
      out.push_back({t, line});
    }
  }
  return out;
}

std::vector<double> TransformOf(const std::string& line) {
  const std::size_t start = line.find(",T=");
  EXPECT_NE(start, std::string::npos) << line;
  std::vector<double> values;
  std::istringstream in(line.substr(start + 3, line.find(',', start + 3) - start - 3));
  for (std::string field; std::getline(in, field, '|');) values.push_back(std::stod(field));
  return values;
}

TEST(AcmiWriterTest, HeaderAndGlobalObject) {
  const std::vector<std::string> lines = Lines(AcmiReplay(TwoUavRecording()));
  ASSERT_GE(lines.size(), 7u);
  EXPECT_EQ(lines[0], "FileType=text/acmi/tacview");
  EXPECT_EQ(lines[1], "FileVersion=2.2");
  EXPECT_EQ(lines[2], "0,ReferenceTime=2000-01-01T00:00:00Z");
  EXPECT_EQ(lines[3], "0,ReferenceLongitude=-140");
  EXPECT_EQ(lines[4], "0,ReferenceLatitude=30");
  bool title = false;
  for (const std::string& line : lines) title = title || line == "0,Title=Wingman 1v1 seed 42";
  EXPECT_TRUE(title);
}

TEST(AcmiWriterTest, OutputIsDeterministic) { EXPECT_EQ(AcmiReplay(TwoUavRecording()), AcmiReplay(TwoUavRecording())); }

TEST(AcmiWriterTest, OneTimeFramePerRecordedFrame) {
  std::vector<double> times;
  for (const std::string& line : Lines(AcmiReplay(TwoUavRecording()))) {
    if (!line.empty() && line[0] == '#') times.push_back(std::stod(line.substr(1)));
  }
  EXPECT_EQ(times, (std::vector<double>{0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0}));
}

TEST(AcmiWriterTest, FirstAppearanceDeclaresTheObjectWithHexIds) {
  const std::vector<TimedLine> lines = TimedLines(AcmiReplay(TwoUavRecording()));
  std::string red_first, blue_first;
  for (const TimedLine& line : lines) {
    if (red_first.empty() && line.text.rfind("101,", 0) == 0) red_first = line.text;
    if (blue_first.empty() && line.text.rfind("102,", 0) == 0) blue_first = line.text;
  }
  for (const std::string_view part :
       {",Name=red0", ",Type=Air+FixedWing", ",Color=Red", ",Coalition=Red", ",CallSign=red0"}) {
    EXPECT_NE(red_first.find(part), std::string::npos) << red_first << " lacks " << part;
  }
  EXPECT_NE(blue_first.find(",Color=Blue"), std::string::npos) << blue_first;
  EXPECT_NE(blue_first.find(",CallSign=blue0"), std::string::npos) << blue_first;
  // later lines carry only the transform
  int red_lines = 0;
  for (const TimedLine& line : lines) {
    if (line.text.rfind("101,", 0) != 0) continue;
    ++red_lines;
    if (red_lines > 1) {
      EXPECT_EQ(line.text.find("Name="), std::string::npos) << line.text;
    }
  }
  EXPECT_EQ(red_lines, 7);
}

TEST(AcmiWriterTest, RemovalLineAppearsOnceAtTheInterceptionTimeAndNothingAfter) {
  const std::vector<TimedLine> lines = TimedLines(AcmiReplay(TwoUavRecording()));
  int removals = 0;
  double removal_t = -1.0;
  bool after_removal = false;
  for (const TimedLine& line : lines) {
    const bool about_blue = line.text.rfind("102,", 0) == 0 || line.text.rfind("-102", 0) == 0;
    if (after_removal) {
      EXPECT_FALSE(about_blue) << "line after removal: " << line.text;
    }
    if (line.text == "-102") {
      ++removals;
      removal_t = line.t_s;
      after_removal = true;
    }
  }
  EXPECT_EQ(removals, 1);
  EXPECT_DOUBLE_EQ(removal_t, 1.5);
  bool destroyed = false;
  for (const TimedLine& line : lines) {
    if (line.text.rfind("0,Event=Destroyed|102|", 0) == 0) {
      destroyed = true;
      EXPECT_DOUBLE_EQ(line.t_s, 1.5);
      EXPECT_NE(line.text.find("blue0 intercepted by red0"), std::string::npos) << line.text;
    }
  }
  EXPECT_TRUE(destroyed);
  for (const TimedLine& line : lines) EXPECT_NE(line.text, "-101") << "red0 was never removed";
}

TEST(AcmiWriterTest, ThousandMetresNorthIsAbout0008993DegreesOfLatitude) {
  const LonLatOffset offset = LocalToLonLatOffset(0.0, 1000.0);
  EXPECT_NEAR(offset.lat_deg, 0.008993, 1e-6);
  EXPECT_DOUBLE_EQ(offset.lon_deg, 0.0);
  // east metres shrink with the reference parallel: 1000 m / (R cos 30 deg)
  EXPECT_NEAR(LocalToLonLatOffset(1000.0, 0.0).lon_deg, 0.008993 / std::cos(std::numbers::pi / 6), 1e-6);
}

TEST(AcmiWriterTest, TransformIsOffsetFromReferenceWithAnglesInDegrees) {
  const std::vector<TimedLine> lines = TimedLines(AcmiReplay(TwoUavRecording()));
  const TimedLine* red_at_1 = nullptr;
  for (const TimedLine& line : lines) {
    if (line.t_s == 1.0 && line.text.rfind("101,", 0) == 0) red_at_1 = &line;
  }
  ASSERT_NE(red_at_1, nullptr);
  const std::vector<double> t = TransformOf(red_at_1->text);
  ASSERT_EQ(t.size(), 6u);
  EXPECT_NEAR(t[0], 0.0, 1e-9);       // offset east: none
  EXPECT_NEAR(t[1], 0.008993, 1e-6);  // 1000 m north of the reference
  EXPECT_NEAR(t[2], 7000.0, 1e-9);    // altitude is z
  EXPECT_NEAR(t[3], 30.0, 1e-3);      // roll is the held phi
  EXPECT_NEAR(t[4], 10.0, 1e-3);      // pitch is gamma
  EXPECT_NEAR(t[5], 270.0, 1e-3);     // yaw: psi = -90 deg wrapped to [0, 360)
}

TEST(AcmiWriterTest, TextValuesEscapeCommas) {
  sim::Recording recording = TwoUavRecording();
  recording.scenario = "a,b";
  bool escaped = false;
  for (const std::string& line : Lines(AcmiReplay(recording))) {
    escaped = escaped || line == "0,Title=Wingman a\\,b seed 42";
  }
  EXPECT_TRUE(escaped);
}

}  // namespace
}  // namespace wingman::io
