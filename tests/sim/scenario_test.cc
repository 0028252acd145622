#include "sim/scenario.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace wingman::sim {
namespace {

TEST(Scenario, ParsesTeamSizes) {
  const Scenario s = ParseScenario("3v2");
  EXPECT_EQ(s.red_count, 3);
  EXPECT_EQ(s.blue_count, 2);
  EXPECT_EQ(s.Name(), "3v2");
  EXPECT_EQ(ParseScenario("1v1").Name(), "1v1");
  EXPECT_EQ(ParseScenario("12v16").blue_count, 16);
}

TEST(Scenario, ParsesLists) {
  const std::vector<Scenario> list = ParseScenarioList("2v1,2v2,3v2");
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[2].Name(), "3v2");
  EXPECT_EQ(ParseScenarioList("1v1").size(), 1u);
  for (const char* bad : {"", "2v1,", ",2v1", "2v1,,2v2", "2v1;2v2"})
    EXPECT_THROW(ParseScenarioList(bad), std::invalid_argument) << bad;
}

TEST(Scenario, RejectsWithAClearMessage) {
  for (const char* bad : {"", "2", "v2", "2v", "2x2", "0v1", "1v0", "-1v2", "2v2v2", "17v1", "a v b", "2v2 "}) {
    SCOPED_TRACE(bad);
    try {
      ParseScenario(bad);
      FAIL() << "accepted " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("expected NvM"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace wingman::sim
