// The evaluation's documents: winrates.json and .md, episodes.csv, the loss causes.
#include "cli/eval.h"

#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/replay_html.h"
#include "io/table.h"

namespace wingman::cli {

namespace {

nlohmann::ordered_json CausesJson(const CauseCounts& counts) {
  nlohmann::ordered_json out;
  for (int c = 0; c < sim::kRemovalCauseCount; ++c)
    out[std::string(sim::RemovalCauseName(static_cast<sim::RemovalCause>(c)))] = counts[c];
  return out;
}

// The share of red's decisions that its shield overrode, rounded to 1e-4.
double OverrideRate(const EvalRow& r) {
  if (r.shield_decisions <= 0) return 0.0;
  return std::round(1e4 * static_cast<double>(r.shield_overrides) / static_cast<double>(r.shield_decisions)) / 1e4;
}

// The paper's Tables II-IV (win / standoff / lose %, 100 episodes, red team vs the matrix game).
struct PaperFigures {
  int win, standoff, lose;
};

std::optional<PaperFigures> PaperCell(const std::string& scenario, double time_limit_s) {
  struct Cell {
    const char* scenario;
    double t;
    PaperFigures figures;
  };
  static const Cell kCells[] = {{"2v1", 60, {26, 74, 0}}, {"2v1", 180, {54, 46, 0}}, {"2v1", 300, {89, 11, 0}},
                                {"2v2", 60, {11, 89, 0}}, {"2v2", 180, {27, 73, 0}}, {"2v2", 300, {65, 35, 0}},
                                {"3v2", 60, {18, 82, 0}}, {"3v2", 180, {35, 65, 0}}, {"3v2", 300, {76, 24, 0}}};
  for (const Cell& c : kCells)
    if (scenario == c.scenario && std::abs(time_limit_s - c.t) < 1e-9) return c.figures;
  return std::nullopt;
}

// The paper's figures for an eval's cell: only against the opponent it flew (the matrix game).
std::optional<PaperFigures> PaperCellFor(const EvalOptions& o, const EvalRow& r) {
  if (o.blue != "matrix") return std::nullopt;
  return PaperCell(r.scenario, r.time_limit_s);
}

}  // namespace

std::string WinratesJson(const EvalOptions& o, const std::vector<EvalRow>& rows) {
  nlohmann::ordered_json doc;
  doc["red"] = o.red;
  doc["blue"] = o.blue;
  doc["seed"] = o.seed;
  doc["rows"] = nlohmann::ordered_json::array();
  for (const EvalRow& r : rows) {
    nlohmann::ordered_json row;
    row["scenario"] = r.scenario;
    row["time_limit_s"] = r.time_limit_s;
    row["episodes"] = r.episodes;
    row["win"] = r.win;
    row["standoff"] = r.standoff;
    row["lose"] = r.lose;
    row["mean_duration_s"] = std::round(r.mean_duration_s * 10.0) / 10.0;
    row["mean_win_time_s"] = std::round(r.mean_win_time_s * 10.0) / 10.0;
    row["mean_lose_time_s"] = std::round(r.mean_lose_time_s * 10.0) / 10.0;
    row["red_survival"] = r.red_survival;
    row["mean_distance_m"] = std::round(r.mean_distance_m);
    row["red_removals"] = CausesJson(r.red_removals);
    row["red_removals_in_losses"] = CausesJson(r.red_removals_in_losses);
    if (r.shield_decisions >= 0) {
      row["shield_decisions"] = r.shield_decisions;
      row["shield_overrides"] = r.shield_overrides;
      row["shield_override_rate"] = OverrideRate(r);
    }
    if (const std::optional<PaperFigures> paper = PaperCellFor(o, r))
      row["paper"] = {{"win", paper->win}, {"standoff", paper->standoff}, {"lose", paper->lose}};
    doc["rows"].push_back(row);
  }
  return doc.dump(2) + "\n";
}

namespace {

// The tables' captions; `quote` marks the names of commands, specs and files (Markdown: "`").
std::string WinratesCaption(const EvalOptions& o, std::string_view quote) {
  return fmt::format("Red {0}{1}{0} vs blue {0}{2}{0}, episodes seeded {3}..{4} (win/standoff/lose from red's side)",
                     quote, o.red, o.blue, o.seed, o.seed + o.episodes - 1);
}

std::string LossCausesCaption(std::string_view quote) {
  return fmt::format(
      "Red UAVs removed, by cause: in the lost episodes, and (in brackets) in every episode of the "
      "cell ({0}episodes.csv{0} has each removal)",
      quote);
}

io::Table WinratesTable(const EvalOptions& o, const std::vector<EvalRow>& rows) {
  io::Table t;
  t.header = {"scenario",
              "time limit",
              "episodes",
              "win",
              "standoff",
              "lose",
              "paper (w/s/l %)",
              "mean win time",
              "mean lose time",
              "red survival",
              "mean red-blue distance"};
  const bool shielded = !rows.empty() && rows.front().shield_decisions >= 0;
  if (shielded) t.header.push_back("shield overrides");
  for (const EvalRow& r : rows) {
    auto mean = [](int n, double time) { return n > 0 ? fmt::format("{:.1f} s", time) : std::string("–"); };
    const std::optional<PaperFigures> paper = PaperCellFor(o, r);
    t.rows.push_back({r.scenario, fmt::format("{:g} s", r.time_limit_s), std::to_string(r.episodes),
                      std::to_string(r.win), std::to_string(r.standoff), std::to_string(r.lose),
                      paper ? fmt::format("{}/{}/{}", paper->win, paper->standoff, paper->lose) : "–",
                      mean(r.win, r.mean_win_time_s), mean(r.lose, r.mean_lose_time_s),
                      fmt::format("{:.0f}%", 100.0 * r.red_survival), fmt::format("{:.0f} m", r.mean_distance_m)});
    if (shielded) t.rows.back().push_back(fmt::format("{:.2f}%", 100.0 * OverrideRate(r)));
  }
  return t;
}

}  // namespace

std::string WinratesMarkdown(const EvalOptions& o, const std::vector<EvalRow>& rows) {
  return WinratesCaption(o, "`") + "\n\n" + io::MarkdownTable(WinratesTable(o, rows));
}

std::string EpisodesCsv(const std::vector<EpisodeRecord>& episodes) {
  std::string csv =
      "scenario,time_limit_s,seed,outcome,duration_s,removal_t_s,victim,by,cause,shield_decisions,shield_overrides\n";
  for (const EpisodeRecord& e : episodes) {
    const std::string head = fmt::format("{},{:g},{},{},{:.1f}", e.scenario, e.time_limit_s, e.seed,
                                         sim::OutcomeName(e.outcome), e.duration_s);
    // empty for a red without a shield
    const std::string shield =
        e.shield_decisions >= 0 ? fmt::format("{},{}", e.shield_decisions, e.shield_overrides) : std::string(",");
    if (e.removals.empty()) csv += head + ",,,,," + shield + "\n";
    for (const Removal& r : e.removals) {
      csv += fmt::format("{},{:.1f},{},{},{},{}\n", head, r.t_s, e.uav_names[r.victim],
                         r.by >= 0 ? e.uav_names[r.by] : std::string(), sim::RemovalCauseName(r.cause), shield);
    }
  }
  return csv;
}

namespace {

io::Table LossCausesTable(const std::vector<EvalRow>& rows) {
  io::Table t;
  t.header = {"scenario",
              "time limit",
              "lost",
              "intercepted by its target",
              "intercepted by another blue",
              "collided with a teammate",
              "collided with a blue",
              "left the airspace"};
  for (const EvalRow& r : rows) {
    std::vector<std::string> cells = {r.scenario, fmt::format("{:g} s", r.time_limit_s), std::to_string(r.lose)};
    for (int c = 0; c < sim::kRemovalCauseCount; ++c)
      cells.push_back(fmt::format("{} ({})", r.red_removals_in_losses[c], r.red_removals[c]));
    t.rows.push_back(std::move(cells));
  }
  return t;
}

}  // namespace

std::string LossCausesMarkdown(const std::vector<EvalRow>& rows) {
  return LossCausesCaption("`") + "\n\n" + io::MarkdownTable(LossCausesTable(rows));
}

std::string ReportHtmlBody(const EvalOptions& o, const std::vector<EvalRow>& rows) {
  std::string html = "<h1>Wingman evaluation</h1>\n<p>" + io::EscapeHtml(WinratesCaption(o, "")) + "</p>\n" +
                     io::HtmlTable(WinratesTable(o, rows));
  html += "<p>" + io::EscapeHtml(LossCausesCaption("")) + "</p>\n" + io::HtmlTable(LossCausesTable(rows));
  html += "<p>Below: each scenario's first episode at the longest time limit, in the replay viewer.</p>\n";
  return html;
}

}  // namespace wingman::cli
