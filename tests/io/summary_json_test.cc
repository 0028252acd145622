#include "io/summary_json.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

namespace wingman::io {
namespace {

sim::Recording RecordingWithEvents() {
  sim::Recording recording;
  recording.scenario = "2v2";
  recording.seed = 18446744073709551615ull;  // the largest seed must survive
  recording.time_limit_s = 300.0;
  recording.uavs = {
      {"red0", sim::Team::kRed}, {"red1", sim::Team::kRed}, {"blue0", sim::Team::kBlue}, {"blue1", sim::Team::kBlue}};
  recording.events = {{.t_s = 12.3, .kind = sim::EventKind::kInterception, .by = 0, .target = 2},
                      {.t_s = 40.0, .kind = sim::EventKind::kOutOfBounds, .by = -1, .target = 3},
                      {.t_s = 41.5, .kind = sim::EventKind::kCollision, .by = 3, .target = 1}};
  recording.outcome = sim::Outcome::kWin;
  recording.duration_s = 41.5;
  return recording;
}

TEST(SummaryJsonTest, TopLevelFieldsParseBack) {
  const nlohmann::json summary = nlohmann::json::parse(SummaryJson(RecordingWithEvents()));
  EXPECT_EQ(summary.size(), 6u);
  EXPECT_EQ(summary.at("scenario"), "2v2");
  EXPECT_EQ(summary.at("seed").get<std::uint64_t>(), 18446744073709551615ull);
  EXPECT_DOUBLE_EQ(summary.at("time_limit_s").get<double>(), 300.0);
  EXPECT_EQ(summary.at("outcome"), "win");
  EXPECT_DOUBLE_EQ(summary.at("duration_s").get<double>(), 41.5);
}

TEST(SummaryJsonTest, EventsUseNamesAndNullForNoActor) {
  const nlohmann::json events = nlohmann::json::parse(SummaryJson(RecordingWithEvents())).at("events");
  ASSERT_EQ(events.size(), 3u);
  EXPECT_DOUBLE_EQ(events[0].at("t_s").get<double>(), 12.3);
  EXPECT_EQ(events[0].at("kind"), "interception");
  EXPECT_EQ(events[0].at("by"), "red0");
  EXPECT_EQ(events[0].at("target"), "blue0");
  EXPECT_EQ(events[1].at("kind"), "out_of_bounds");
  EXPECT_TRUE(events[1].at("by").is_null());
  EXPECT_EQ(events[1].at("target"), "blue1");
  EXPECT_EQ(events[2].at("kind"), "collision");
  EXPECT_EQ(events[2].at("by"), "blue1");
  EXPECT_EQ(events[2].at("target"), "red1");
}

TEST(SummaryJsonTest, PrettyPrintedWithTwoSpacesInDocumentedKeyOrder) {
  const std::string text = SummaryJson(RecordingWithEvents());
  EXPECT_EQ(text.rfind("{\n  \"scenario\": \"2v2\",\n  \"seed\": ", 0), 0u) << text;
  EXPECT_LT(text.find("\"time_limit_s\""), text.find("\"outcome\""));
  EXPECT_LT(text.find("\"duration_s\""), text.find("\"events\""));
  EXPECT_NE(text.find("\n      \"by\": null,"), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
}

TEST(SummaryJsonTest, NoEventsGiveAnEmptyList) {
  sim::Recording recording;
  recording.scenario = "1v1";
  const nlohmann::json summary = nlohmann::json::parse(SummaryJson(recording));
  ASSERT_TRUE(summary.at("events").is_array());
  EXPECT_TRUE(summary.at("events").empty());
  EXPECT_EQ(summary.at("outcome"), "ongoing");
}

}  // namespace
}  // namespace wingman::io
