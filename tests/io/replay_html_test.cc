#include "io/replay_html.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "io/table.h"
#include "io/viewer_bundle.h"
#include "sim/engagement.h"
#include "sim/matrix_game.h"
#include "sim/policy.h"
#include "sim/scenario.h"

namespace wingman::io {
namespace {

constexpr std::string_view kDataOpen = "<script type=\"application/json\" class=\"wingman-replay\">";

/// A real engagement with removals: matrix game against matrix game, 2v2.
sim::Recording RecordedEngagement(const sim::Model& model) {
  sim::Recording recording;
  sim::Engagement engagement(model, sim::ParseScenario("2v2"), 120.0, 5, &recording);
  sim::MatrixGamePolicy red, blue;
  recording.series_names = {"red0 pursuit reward", "red1 pursuit reward"};
  recording.series_values.push_back({0.5, std::nan("")});
  double decided_at = 0.0;
  sim::RunEngagement(engagement, red, blue, 5, [&](const sim::Engagement& e) {
    recording.series_values.push_back({e.time_s() / 100.0, std::nan("")});
    sim::DecisionLabels labels{decided_at, {3, 2, -1, 0}, {sim::Role::kPursuit, sim::Role::kBait, {}, {}}};
    recording.labels.push_back(labels);
    decided_at = e.time_s();
  });
  return recording;
}

/// Every replay document a page holds, parsed back.
std::vector<nlohmann::json> EmbeddedReplays(const std::string& page) {
  std::vector<nlohmann::json> docs;
  for (std::size_t at = page.find(kDataOpen); at != std::string::npos; at = page.find(kDataOpen, at + 1)) {
    const std::size_t begin = at + kDataOpen.size();
    const std::size_t end = page.find("</script>", begin);
    docs.push_back(nlohmann::json::parse(page.substr(begin, end - begin)));
  }
  return docs;
}

TEST(ReplayHtmlTest, EmbeddedDataRoundTripsToTheRecording) {
  const sim::Model model;
  const sim::Recording rec = RecordedEngagement(model);
  ASSERT_FALSE(rec.events.empty());
  const std::vector<nlohmann::json> docs = EmbeddedReplays(
      ViewerPage("t", "", {ReplayDataJson(rec, model, {"2v2", "2v2: matrix vs matrix", "matrix", "matrix"})}));
  ASSERT_EQ(docs.size(), 1u);
  const nlohmann::json& d = docs[0];
  EXPECT_EQ(d.at("format"), "wingman-replay");
  EXPECT_EQ(d.at("version"), 1);
  EXPECT_EQ(d.at("scenario"), "2v2");
  EXPECT_EQ(d.at("outcome"), std::string(sim::OutcomeName(rec.outcome)));
  EXPECT_NEAR(d.at("duration_s").get<double>(), rec.duration_s, 5e-4);
  EXPECT_EQ(d.at("airspace").at("ceiling_m").get<double>(), model.airspace.altitude_max_m);
  EXPECT_NEAR(d.at("interception").at("antenna_train_max_deg").get<double>(), 5.0, 1e-12);
  ASSERT_EQ(d.at("uavs").size(), rec.uavs.size());
  EXPECT_EQ(d.at("uavs")[3].at("name"), "blue1");
  EXPECT_EQ(d.at("uavs")[3].at("team"), "blue");

  const nlohmann::json& frames = d.at("frames");
  ASSERT_EQ(frames.at("t").size(), rec.frames.size());
  for (std::size_t f = 0; f < rec.frames.size(); ++f) {
    EXPECT_NEAR(frames.at("t")[f].get<double>(), rec.frames[f].t_s, 5e-4);
    for (std::size_t k = 0; k < rec.uavs.size(); ++k) {
      const nlohmann::json& u = frames.at("uav")[k];
      const sim::UavState& s = rec.frames[f].states[k];
      ASSERT_NEAR(u.at("x")[f].get<double>(), s.x_m, 0.05 + 1e-9);
      ASSERT_NEAR(u.at("y")[f].get<double>(), s.y_m, 0.05 + 1e-9);
      ASSERT_NEAR(u.at("z")[f].get<double>(), s.z_m, 0.05 + 1e-9);
      ASSERT_NEAR(u.at("v")[f].get<double>(), s.v_mps, 0.05 + 1e-9);
      ASSERT_NEAR(u.at("gamma")[f].get<double>(), s.gamma_rad, 5e-6 + 1e-12);
      ASSERT_NEAR(u.at("psi")[f].get<double>(), s.psi_rad, 5e-6 + 1e-12);
      ASSERT_NEAR(u.at("phi")[f].get<double>(), rec.frames[f].controls[k].phi_rad, 5e-6 + 1e-12);
      ASSERT_EQ(u.at("alive")[f].get<int>(), rec.frames[f].alive[k]);
    }
  }
  ASSERT_EQ(d.at("events").size(), rec.events.size());
  for (std::size_t e = 0; e < rec.events.size(); ++e) {
    EXPECT_NEAR(d.at("events")[e].at("t_s").get<double>(), rec.events[e].t_s, 5e-4);
    EXPECT_EQ(d.at("events")[e].at("kind"), std::string(sim::EventKindName(rec.events[e].kind)));
    EXPECT_EQ(d.at("events")[e].at("by").get<int>(), rec.events[e].by);
    EXPECT_EQ(d.at("events")[e].at("target").get<int>(), rec.events[e].target);
  }
  const nlohmann::json& decisions = d.at("decisions");
  ASSERT_EQ(decisions.at("t").size(), rec.labels.size());
  EXPECT_EQ(decisions.at("t")[0].get<double>(), 0.0);
  EXPECT_EQ(decisions.at("target")[1], nlohmann::json({3, 2, -1, 0}));
  EXPECT_EQ(decisions.at("role")[1], nlohmann::json({"pursuit", "bait", nullptr, nullptr}));
  const nlohmann::json& series = d.at("series");
  EXPECT_EQ(series.at("names"), nlohmann::json({"red0 pursuit reward", "red1 pursuit reward"}));
  ASSERT_EQ(series.at("values").size(), rec.series_values.size());
  EXPECT_EQ(series.at("values")[0], nlohmann::json({0.5, nullptr}));  // NaN: null
  EXPECT_NEAR(series.at("values")[2][0].get<double>(), rec.series_values[2][0], 5e-7);
}

TEST(ReplayHtmlTest, HostileNamesCannotCloseTheScriptOrInjectMarkup) {
  const sim::Model model;
  sim::Recording rec = RecordedEngagement(model);
  const std::string hostile = "</script><script>alert(1)</script><!-- & \"'";
  rec.uavs[0].name = hostile;
  const std::string page = ViewerPage(hostile, "", {ReplayDataJson(rec, model, {"x", hostile, hostile, "matrix"})});
  const std::vector<nlohmann::json> docs = EmbeddedReplays(page);
  ASSERT_EQ(docs.size(), 1u);
  EXPECT_EQ(docs[0].at("title"), hostile);
  EXPECT_EQ(docs[0].at("uavs")[0].at("name"), hostile);
  EXPECT_EQ(page.find("<script>alert"), std::string::npos);
  EXPECT_NE(page.find("<title>&lt;/script&gt;&lt;script&gt;alert(1)"), std::string::npos);
}

TEST(ReplayHtmlTest, PageInlinesTheViewerAndHoldsEveryReplayAndTheReport) {
  const sim::Model model;
  const sim::Recording rec = RecordedEngagement(model);
  const std::string a = ReplayDataJson(rec, model, {"2v1", "a", "r", "b"});
  const std::string b = ReplayDataJson(rec, model, {"2v2", "b", "r", "b"});
  const std::string page = ViewerPage("report", "<table><tr><td>1</td></tr></table>\n", {a, b});
  EXPECT_EQ(page.rfind("<!doctype html>", 0), 0u);
  EXPECT_EQ(EmbeddedReplays(page).size(), 2u);
  EXPECT_NE(page.find("<section id=\"wingman-report\">\n<table>"), std::string::npos);
  const std::string_view bundle = ViewerBundle();
  ASSERT_GT(bundle.size(), 100000u);  // three.js alone is larger
  EXPECT_NE(page.find(bundle), std::string::npos);
  EXPECT_EQ(bundle.find("</script"), std::string_view::npos);
}

TEST(ReplayHtmlTest, EscapeHtmlEscapesTheFiveSpecials) {
  EXPECT_EQ(EscapeHtml("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
  EXPECT_EQ(EscapeHtml("plain"), "plain");
}

}  // namespace
}  // namespace wingman::io
