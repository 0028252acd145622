#include "io/replay_html.h"

#include <cassert>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/table.h"
#include "io/viewer_bundle.h"

namespace wingman::io {

namespace {

std::string Number(double v, int decimals) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : std::string("null");
}

// Columns of numbers at a fixed precision: far smaller than shortest round-trip
// doubles, and exact enough for a viewer (10 cm, 10 microradians).
struct Column {
  const char* key;
  int decimals;
  double (*field)(const sim::Frame& frame, std::size_t uav);
};
constexpr Column kColumns[] = {
    {"x", 1, [](const sim::Frame& f, std::size_t k) { return f.states[k].x_m; }},
    {"y", 1, [](const sim::Frame& f, std::size_t k) { return f.states[k].y_m; }},
    {"z", 1, [](const sim::Frame& f, std::size_t k) { return f.states[k].z_m; }},
    {"v", 1, [](const sim::Frame& f, std::size_t k) { return f.states[k].v_mps; }},
    {"gamma", 5, [](const sim::Frame& f, std::size_t k) { return f.states[k].gamma_rad; }},
    {"psi", 5, [](const sim::Frame& f, std::size_t k) { return f.states[k].psi_rad; }},
    {"phi", 5, [](const sim::Frame& f, std::size_t k) { return f.controls[k].phi_rad; }},
    {"alive", 0, [](const sim::Frame& f, std::size_t k) { return static_cast<double>(f.alive[k]); }},
};

std::string Json(const nlohmann::ordered_json& j) { return j.dump(); }

std::string FramesJson(const sim::Recording& rec) {
  std::string out = "{\"t\":[";
  for (std::size_t f = 0; f < rec.frames.size(); ++f) {
    if (f > 0) out += ',';
    out += Number(rec.frames[f].t_s, 3);
  }
  out += "],\"uav\":[";
  for (std::size_t k = 0; k < rec.uavs.size(); ++k) {
    out += k > 0 ? ",{" : "{";
    for (const Column& c : kColumns) {
      if (&c != kColumns) out += ',';
      out += fmt::format("\"{}\":[", c.key);
      for (std::size_t f = 0; f < rec.frames.size(); ++f) {
        if (f > 0) out += ',';
        out += Number(c.field(rec.frames[f], k), c.decimals);
      }
      out += ']';
    }
    out += '}';
  }
  return out + "]}";
}

std::string LabelsJson(const sim::Recording& rec) {
  nlohmann::ordered_json t = nlohmann::ordered_json::array();
  nlohmann::ordered_json target = nlohmann::ordered_json::array();
  nlohmann::ordered_json role = nlohmann::ordered_json::array();
  for (const sim::DecisionLabels& l : rec.labels) {
    t.push_back(std::round(l.t_s * 1000.0) / 1000.0);
    target.push_back(l.target);
    nlohmann::ordered_json roles = nlohmann::ordered_json::array();
    for (const std::optional<sim::Role>& r : l.role)
      roles.push_back(r ? nlohmann::ordered_json(*r == sim::Role::kBait ? "bait" : "pursuit")
                        : nlohmann::ordered_json());
    role.push_back(std::move(roles));
  }
  return fmt::format("{{\"t\":{},\"target\":{},\"role\":{}}}", Json(t), Json(target), Json(role));
}

// series_values[k] belongs to the k-th decision frame (as the plots read it).
std::string SeriesJson(const sim::Recording& rec) {
  std::string t = "[";
  std::string values = "[";
  std::size_t k = 0;
  for (const sim::Frame& frame : rec.frames) {
    if (!frame.decision || k == rec.series_values.size()) continue;
    const std::vector<double>& row = rec.series_values[k];
    assert(row.size() == rec.series_names.size());
    if (k > 0) {
      t += ',';
      values += ',';
    }
    t += Number(frame.t_s, 3);
    values += '[';
    for (std::size_t s = 0; s < row.size(); ++s) {
      if (s > 0) values += ',';
      values += Number(row[s], 6);
    }
    values += ']';
    ++k;
  }
  return fmt::format("{{\"names\":{},\"t\":{}],\"values\":{}]}}", Json(rec.series_names), t, values);
}

std::string EventsJson(const sim::Recording& rec) {
  nlohmann::ordered_json events = nlohmann::ordered_json::array();
  for (const sim::Event& e : rec.events)
    events.push_back({{"t_s", std::round(e.t_s * 1000.0) / 1000.0},
                      {"kind", std::string(sim::EventKindName(e.kind))},
                      {"by", e.by},
                      {"target", e.target}});
  return Json(events);
}

// '<' cannot start "</script" or "<!--" inside the page's data element once escaped.
std::string EscapeForScript(std::string json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

}  // namespace

std::string ReplayDataJson(const sim::Recording& rec, const sim::Model& model, const ReplayInfo& info) {
  nlohmann::ordered_json head;
  head["format"] = "wingman-replay";
  head["version"] = 1;
  head["name"] = info.name;
  head["title"] = info.title;
  head["red_policy"] = info.red_policy;
  head["blue_policy"] = info.blue_policy;
  head["scenario"] = rec.scenario;
  head["seed"] = rec.seed;
  head["time_limit_s"] = rec.time_limit_s;
  head["outcome"] = std::string(sim::OutcomeName(rec.outcome));
  head["duration_s"] = std::round(rec.duration_s * 1000.0) / 1000.0;
  head["airspace"] = {{"floor_m", model.airspace.altitude_min_m}, {"ceiling_m", model.airspace.altitude_max_m}};
  head["interception"] = {{"range_m", model.interception.range_m},
                          {"antenna_train_max_deg", model.interception.antenna_train_max_rad / sim::kDegToRad},
                          {"aspect_max_deg", model.interception.aspect_max_rad / sim::kDegToRad}};
  nlohmann::ordered_json uavs = nlohmann::ordered_json::array();
  for (const sim::RecordedUav& u : rec.uavs) uavs.push_back({{"name", u.name}, {"team", sim::TeamName(u.team)}});
  head["uavs"] = std::move(uavs);
  std::string doc = head.dump();
  doc.pop_back();  // the closing brace: the bulky members follow
  doc += ",\"frames\":" + FramesJson(rec);
  doc += ",\"decisions\":" + LabelsJson(rec);
  doc += ",\"series\":" + SeriesJson(rec);
  doc += ",\"events\":" + EventsJson(rec);
  doc += '}';
  return EscapeForScript(std::move(doc));
}

std::string ViewerPage(std::string_view title, std::string_view report_html,
                       const std::vector<std::string>& replays_json) {
  std::string page = fmt::format(
      "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<meta name=\"generator\" content=\"wingman\">\n<title>{}</title>\n</head>\n<body>\n",
      EscapeHtml(title));
  if (!report_html.empty()) page += fmt::format("<section id=\"wingman-report\">\n{}</section>\n", report_html);
  for (const std::string& json : replays_json)
    page += "<script type=\"application/json\" class=\"wingman-replay\">" + json + "</script>\n";
  page += "<script>\n";
  page += ViewerBundle();
  page += "\n</script>\n</body>\n</html>\n";
  return page;
}

}  // namespace wingman::io
