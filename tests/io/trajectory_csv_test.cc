#include "io/trajectory_csv.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace wingman::io {
namespace {

// red0 and blue0; frames every 0.5 s, decisions every 1 s; blue0 is removed at
// t = 1.5 s and keeps its last state from then on.
sim::Recording TwoUavRecording() {
  sim::Recording recording;
  recording.scenario = "1v1";
  recording.uavs = {{"red0", sim::Team::kRed}, {"blue0", sim::Team::kBlue}};
  for (int k = 0; k <= 6; ++k) {
    const double t = 0.5 * k;
    sim::Frame frame;
    frame.t_s = t;
    frame.decision = k % 2 == 0;
    const double blue_t = t < 1.5 ? t : 1.5;
    frame.states = {{.x_m = 100.0 * t, .y_m = 0.0, .z_m = 7000.0, .v_mps = 200.0, .gamma_rad = 0.1, .psi_rad = 1.0},
                    {.x_m = 5000.0 - 100.0 * blue_t, .y_m = 20.0, .z_m = 6500.0, .v_mps = 180.0}};
    frame.controls = {{.nx = 0.5, .nz = 1.0, .phi_rad = 0.25}, {}};
    frame.alive = {1, static_cast<std::uint8_t>(t < 1.5 ? 1 : 0)};
    recording.frames.push_back(frame);
  }
  return recording;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> RowsOf(const std::vector<std::string>& lines, const std::string& uav) {
  std::vector<std::string> rows;
  for (const std::string& line : lines) {
    if (line.find("," + uav + ",") != std::string::npos) rows.push_back(line);
  }
  return rows;
}

TEST(TrajectoryCsvTest, HeaderIsExact) {
  const std::vector<std::string> lines = Lines(TrajectoryCsv(TwoUavRecording()));
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "t_s,uav,team,x_m,y_m,z_m,v_mps,gamma_rad,psi_rad,nx,nz,phi_rad,alive");
}

TEST(TrajectoryCsvTest, OneRowPerDecisionFrameWhileAliveThenOneRemovalRow) {
  const std::vector<std::string> lines = Lines(TrajectoryCsv(TwoUavRecording()));
  EXPECT_EQ(lines.size(), 1u + 4u + 3u);  // red0 at 4 decisions; blue0 at 0, 1 and its removal
  const std::vector<std::string> red = RowsOf(lines, "red0");
  ASSERT_EQ(red.size(), 4u);
  EXPECT_EQ(red[3].substr(0, 9), "3.000000,");
  EXPECT_EQ(red[3].back(), '1');

  const std::vector<std::string> blue = RowsOf(lines, "blue0");
  ASSERT_EQ(blue.size(), 3u);
  EXPECT_EQ(blue[1].substr(0, 9), "1.000000,");
  EXPECT_EQ(blue[1].back(), '1');
  // the removal row comes at the first decision after t = 1.5 s, with the last state.
  EXPECT_EQ(blue[2].substr(0, 9), "2.000000,");
  EXPECT_EQ(blue[2].back(), '0');
  EXPECT_NE(blue[2].find(",4850.000000,"), std::string::npos) << blue[2];
}

TEST(TrajectoryCsvTest, RowHoldsStateControlsAndTeam) {
  const std::vector<std::string> red = RowsOf(Lines(TrajectoryCsv(TwoUavRecording())), "red0");
  ASSERT_GE(red.size(), 2u);
  EXPECT_EQ(red[1], "1.000000,red0,red,100.000000,0.000000,7000.000000,200.000000,0.1,1,0.5,1,0.25,1");
  const std::vector<std::string> blue = RowsOf(Lines(TrajectoryCsv(TwoUavRecording())), "blue0");
  ASSERT_FALSE(blue.empty());
  EXPECT_NE(blue[0].find(",blue0,blue,"), std::string::npos) << blue[0];
}

TEST(TrajectoryCsvTest, AnglesKeepNineSignificantDigits) {
  sim::Recording recording = TwoUavRecording();
  recording.frames[0].states[0].psi_rad = 3.14159265358979;
  const std::vector<std::string> red = RowsOf(Lines(TrajectoryCsv(recording)), "red0");
  ASSERT_FALSE(red.empty());
  EXPECT_NE(red[0].find(",3.14159265,"), std::string::npos) << red[0];
}

TEST(TrajectoryCsvTest, FinalFrameIsWrittenEvenWhenNotADecision) {
  sim::Recording recording = TwoUavRecording();
  recording.frames.pop_back();  // now ends at t = 2.5 s, a substep frame
  const std::vector<std::string> lines = Lines(TrajectoryCsv(recording));
  const std::vector<std::string> red = RowsOf(lines, "red0");
  ASSERT_EQ(red.size(), 4u);  // t = 0, 1, 2 and the final 2.5
  EXPECT_EQ(red[3].substr(0, 9), "2.500000,");
  EXPECT_EQ(RowsOf(lines, "blue0").size(), 3u);  // its removal row is still written once
}

TEST(TrajectoryCsvTest, EmptyRecordingGivesOnlyTheHeader) {
  EXPECT_EQ(TrajectoryCsv(sim::Recording{}), std::string(kTrajectoryCsvHeader) + "\n");
}

}  // namespace
}  // namespace wingman::io
