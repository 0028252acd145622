#include "cli/ladder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <set>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/errors.h"
#include "cli/eval.h"
#include "cli/number_options.h"
#include "cli/output_folder.h"
#include "cli/policy_spec.h"
#include "cli/simulate.h"
#include "config/config.h"
#include "io/atomic_file.h"
#include "io/plot.h"
#include "io/table.h"
#include "ladder/ratings.h"
#include "rl/model_file.h"
#include "rl/stage_files.h"
#include "sim/scenario.h"

namespace wingman::cli {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

constexpr const char* kAnchorSpec = "matrix";
constexpr double kAnchorRating = 1000.0;
constexpr const char* kStateFile = "pairings.json";

struct Cell {
  std::string scenario;  // canonical NvM
  double time_limit_s = 0.0;
  std::string Label() const { return fmt::format("{} @ {:g} s", scenario, time_limit_s); }
};

// The digest of every model file each policy flies, by policy name: a ladder resumed
// after a model changed would rate two different policies under one name.
ordered_json ModelDigests(const std::vector<LadderPolicy>& policies) {
  ordered_json j = ordered_json::object();
  for (const LadderPolicy& p : policies) {
    const PolicySpec spec = ParsePolicySpec(p.spec, "--policy");
    for (const std::string& file : {spec.pursuit_model, spec.bait_model})
      if (!file.empty()) j[p.name][file] = rl::Digest(rl::ReadModelFile(file));
  }
  return j;
}

// Everything a ladder's results depend on: a resumed ladder must match it exactly.
ordered_json Identity(const std::vector<LadderPolicy>& policies, const std::vector<Cell>& cells, const LadderOptions& o,
                      const config::Settings& settings) {
  ordered_json j;
  j["policies"] = ordered_json::array();
  for (const LadderPolicy& p : policies) j["policies"].push_back({{"name", p.name}, {"spec", p.spec}});
  j["cells"] = ordered_json::array();
  for (const Cell& c : cells) j["cells"].push_back({{"scenario", c.scenario}, {"time_limit_s", c.time_limit_s}});
  j["episodes"] = o.episodes;
  j["seed"] = o.seed;
  j["settings_toml"] = config::ToToml(settings);
  j["models"] = ModelDigests(policies);
  return j;
}

// The eval options every pairing flies, with red and blue left to fill in.
EvalOptions PairingOptions(const LadderOptions& o) {
  EvalOptions e;
  e.scenarios = o.scenarios;
  e.time_limits_s = o.time_limits_s;
  e.episodes = o.episodes;
  e.seed = o.seed;
  e.jobs = o.jobs;
  e.comm = o.comm;
  e.progress = false;
  return e;
}

void CheckOptions(const LadderOptions& o) {
  if (o.bootstrap < 100 || o.bootstrap > 100000)
    throw UsageError(fmt::format("--bootstrap {}: expected 100 to 100000 resamples", o.bootstrap));
  CheckEvalOptions(PairingOptions(o));  // scenarios, time limits, episodes, seed, jobs
}

std::vector<Cell> Cells(const LadderOptions& o) {
  std::vector<Cell> cells;
  for (const std::string& name : o.scenarios)  // checked by CheckOptions
    for (double t : o.time_limits_s) cells.push_back({sim::ParseScenario(name).Name(), t});
  return cells;
}

// The ladder's progress: each finished pairing's tallies by cell, keyed "red\tblue".
using Progress = std::map<std::string, std::vector<ladder::Tally>>;

std::string Key(const LadderPolicy& red, const LadderPolicy& blue) { return red.name + "\t" + blue.name; }

std::string StateJson(const ordered_json& identity, const std::vector<LadderPolicy>& policies, const Progress& done) {
  ordered_json j;
  j["identity"] = identity;
  j["pairings"] = ordered_json::array();
  for (const LadderPolicy& red : policies) {
    for (const LadderPolicy& blue : policies) {
      const auto it = done.find(Key(red, blue));
      if (it == done.end()) continue;
      ordered_json cells = ordered_json::array();
      for (const ladder::Tally& t : it->second) cells.push_back({t.win, t.standoff, t.lose});
      j["pairings"].push_back({{"red", red.name}, {"blue", blue.name}, {"cells", cells}});
    }
  }
  return j.dump(1) + "\n";
}

// The finished pairings held in a progress file's text (`origin` names it in errors).
Progress ParseProgress(const std::string& text, const ordered_json& identity, std::size_t cells,
                       const std::string& origin) {
  if (text.empty()) return {};
  ordered_json j;
  try {
    j = ordered_json::parse(text);
  } catch (const std::exception& e) {
    throw UsageError(fmt::format("{}: not a ladder's progress ({}); start over with --force", origin, e.what()));
  }
  // compared as unordered objects: the file's key order is not the ladder's identity
  auto unordered = [](const ordered_json& o) { return nlohmann::json::parse(o.dump()); };
  nlohmann::json theirs = j.is_object() && j.contains("identity") ? unordered(j["identity"]) : nlohmann::json();
  nlohmann::json ours = unordered(identity);
  const nlohmann::json their_models = theirs.is_object() ? theirs["models"] : nlohmann::json();
  if (theirs.is_object()) theirs.erase("models");
  ours.erase("models");
  // their settings as this build reads them: a build with more keys resumes an older one's ladder
  if (theirs.is_object() && theirs.contains("settings_toml") && theirs["settings_toml"].is_string()) {
    config::Settings written;
    config::ApplyToml(written, theirs["settings_toml"].get<std::string>(), origin + "'s settings");
    theirs["settings_toml"] = config::ToToml(written);
  }
  if (theirs != ours) {
    throw UsageError(
        fmt::format("{}: the ladder there flies other policies, cells, episodes, seed or settings: "
                    "resume with the same arguments, or start over with --force",
                    origin));
  }
  if (their_models.is_null())
    throw UsageError(fmt::format(
        "{}: written before ladders recorded their models' digests, so its pairings may have flown other model files: "
        "start over with --force",
        origin));
  const nlohmann::json our_models = unordered(identity["models"]);
  for (const auto& [name, files] : our_models.items()) {
    for (const auto& [file, digest] : files.items()) {
      const nlohmann::json recorded =
          their_models.contains(name) ? their_models[name].value(file, nlohmann::json()) : nlohmann::json();
      if (recorded != digest)
        throw UsageError(fmt::format(
            "{}: policy {}'s model {} changed since the ladder flew it (digest {}, recorded {}): start over with "
            "--force, or fly the old file under another path",
            origin, name, file, digest.get<std::string>(),
            recorded.is_string() ? recorded.get<std::string>() : "none"));
    }
  }
  Progress done;
  try {
    for (const ordered_json& p : j.at("pairings")) {
      std::vector<ladder::Tally> tallies;
      for (const ordered_json& c : p.at("cells"))
        tallies.push_back({c.at(0).get<int>(), c.at(1).get<int>(), c.at(2).get<int>()});
      if (tallies.size() != cells) throw std::runtime_error("a pairing holds the wrong number of cells");
      done[p.at("red").get<std::string>() + "\t" + p.at("blue").get<std::string>()] = tallies;
    }
  } catch (const std::exception& e) {
    throw UsageError(fmt::format("{}: not a ladder's progress ({}); start over with --force", origin, e.what()));
  }
  return done;
}

std::vector<ladder::CellResults> Results(const std::vector<LadderPolicy>& policies, std::size_t cells,
                                         const Progress& done) {
  const int n = static_cast<int>(policies.size());
  std::vector<ladder::CellResults> results(cells, ladder::CellResults(n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const std::vector<ladder::Tally>& t = done.at(Key(policies[i], policies[j]));
      for (std::size_t c = 0; c < cells; ++c) results[c].tally[i][j] = t[c];
    }
  return results;
}

std::string Elo(double r) { return fmt::format("{:.0f}", r); }
std::string Span(const ladder::Interval& i) { return fmt::format("{:.0f} – {:.0f}", i.low, i.high); }

ordered_json RatingsJson(const std::vector<LadderPolicy>& policies, const ladder::RatingsWithIntervals& r) {
  ordered_json out = ordered_json::array();
  for (std::size_t i = 0; i < policies.size(); ++i)
    out.push_back({{"name", policies[i].name},
                   {"rating", r.estimate.rating[i]},
                   {"low", r.rating[i].low},
                   {"high", r.rating[i].high}});
  return out;
}

struct Report {
  std::vector<LadderPolicy> policies;
  std::vector<Cell> cells;
  std::vector<ladder::CellResults> results;
  std::vector<ladder::RatingsWithIntervals> per_cell;
  ladder::RatingsWithIntervals pooled;
  // pooled over the cells: red i against blue j
  ladder::Tally Pooled(int i, int j) const {
    ladder::Tally t;
    for (const ladder::CellResults& c : results) {
      t.win += c.tally[i][j].win;
      t.standoff += c.tally[i][j].standoff;
      t.lose += c.tally[i][j].lose;
    }
    return t;
  }
  // a policy's mean score over every episode it flew, either side
  double Score(int i) const {
    double score = 0.0;
    int episodes = 0;
    for (int j = 0; j < static_cast<int>(policies.size()); ++j) {
      if (i == j) continue;
      const ladder::Tally red = Pooled(i, j), blue = Pooled(j, i);
      score += red.win + 0.5 * red.standoff + blue.lose + 0.5 * blue.standoff;
      episodes += red.episodes() + blue.episodes();
    }
    return episodes > 0 ? score / episodes : 0.0;
  }
  std::vector<int> ByRating() const {
    std::vector<int> order(policies.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return pooled.estimate.rating[a] > pooled.estimate.rating[b]; });
    return order;
  }
};

std::string LadderJson(const Report& r, const LadderOptions& o) {
  ordered_json j;
  j["anchor"] = {{"spec", kAnchorSpec}, {"rating", kAnchorRating}};
  j["episodes"] = o.episodes;
  j["seed"] = o.seed;
  j["bootstrap"] = o.bootstrap;
  j["interval"] = 0.95;
  j["policies"] = ordered_json::array();
  for (const LadderPolicy& p : r.policies) j["policies"].push_back({{"name", p.name}, {"spec", p.spec}});
  j["pooled"] = {{"ratings", RatingsJson(r.policies, r.pooled)}, {"red_advantage", ordered_json::array()}};
  j["cells"] = ordered_json::array();
  for (std::size_t c = 0; c < r.cells.size(); ++c) {
    j["pooled"]["red_advantage"].push_back({{"cell", r.cells[c].Label()},
                                            {"elo", r.pooled.estimate.red_advantage[c]},
                                            {"low", r.pooled.red_advantage[c].low},
                                            {"high", r.pooled.red_advantage[c].high}});
    ordered_json results = ordered_json::array();
    for (std::size_t i = 0; i < r.policies.size(); ++i)
      for (std::size_t k = 0; k < r.policies.size(); ++k) {
        if (i == k) continue;
        const ladder::Tally& t = r.results[c].tally[i][k];
        results.push_back({{"red", r.policies[i].name},
                           {"blue", r.policies[k].name},
                           {"win", t.win},
                           {"standoff", t.standoff},
                           {"lose", t.lose}});
      }
    j["cells"].push_back({{"scenario", r.cells[c].scenario},
                          {"time_limit_s", r.cells[c].time_limit_s},
                          {"ratings", RatingsJson(r.policies, r.per_cell[c])},
                          {"red_advantage",
                           {{"elo", r.per_cell[c].estimate.red_advantage[0]},
                            {"low", r.per_cell[c].red_advantage[0].low},
                            {"high", r.per_cell[c].red_advantage[0].high}}},
                          {"results", results}});
  }
  return j.dump(1) + "\n";
}

// The tables, as Markdown (`html` false) or HTML.
std::string Tables(const Report& r, const LadderOptions& o, bool html) {
  const auto table = [&](const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
    std::string t;
    if (html) {
      t += "<table><tr>";
      for (const std::string& h : header) t += "<th>" + io::EscapeHtml(h) + "</th>";
      t += "</tr>\n";
      for (const auto& row : rows) {
        t += "<tr>";
        for (const std::string& cell : row) t += "<td>" + io::EscapeHtml(cell) + "</td>";
        t += "</tr>\n";
      }
      return t + "</table>\n";
    }
    t += "| " + fmt::format("{}", fmt::join(header, " | ")) + " |\n|";
    for (std::size_t k = 0; k < header.size(); ++k) t += "---|";
    t += "\n";
    for (const auto& row : rows) t += "| " + fmt::format("{}", fmt::join(row, " | ")) + " |\n";
    return t;
  };
  const auto heading = [&](const std::string& text) {
    return html ? "<h2>" + io::EscapeHtml(text) + "</h2>\n" : "\n## " + text + "\n\n";
  };
  const auto paragraph = [&](const std::string& text) {
    return html ? "<p>" + io::EscapeHtml(text) + "</p>\n" : text + "\n\n";
  };
  const std::vector<int> order = r.ByRating();
  std::string out = paragraph(fmt::format(
      "Ratings by maximum likelihood (Bradley–Terry / Elo, a standoff counting half, a side term per cell), "
      "anchored at `{}` = {:.0f}, with 95 % bootstrap intervals ({} resamples of the episodes). {} episodes per "
      "pairing and cell, seeds {}–{}; every pairing flown with each policy on both sides.",
      kAnchorSpec, kAnchorRating, o.bootstrap, o.episodes, o.seed,
      o.seed + static_cast<std::uint64_t>(o.episodes) - 1));
  out += heading("Pooled over the cells");
  std::vector<std::vector<std::string>> rows;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int i = order[k];
    rows.push_back({std::to_string(k + 1), r.policies[i].name, "`" + r.policies[i].spec + "`",
                    Elo(r.pooled.estimate.rating[i]), Span(r.pooled.rating[i]), fmt::format("{:.3f}", r.Score(i))});
  }
  out += table({"rank", "policy", "spec", "rating", "95 % interval", "mean score"}, rows);
  std::vector<std::string> header = {"policy"};
  for (const Cell& c : r.cells) header.push_back(c.Label());
  rows.clear();
  for (int i : order) {
    std::vector<std::string> row = {r.policies[i].name};
    for (std::size_t c = 0; c < r.cells.size(); ++c)
      row.push_back(fmt::format("{} ({})", Elo(r.per_cell[c].estimate.rating[i]), Span(r.per_cell[c].rating[i])));
    rows.push_back(row);
  }
  std::vector<std::string> side = {"red's side advantage"};
  for (std::size_t c = 0; c < r.cells.size(); ++c)
    side.push_back(
        fmt::format("{} ({})", Elo(r.per_cell[c].estimate.red_advantage[0]), Span(r.per_cell[c].red_advantage[0])));
  rows.push_back(side);
  out += heading("Per cell: rating (95 % interval)");
  out += table(header, rows);
  header = {"red \\ blue"};
  for (int j : order) header.push_back(r.policies[j].name);
  rows.clear();
  for (int i : order) {
    std::vector<std::string> row = {r.policies[i].name};
    for (int j : order) {
      if (i == j) {
        row.push_back("–");
        continue;
      }
      const ladder::Tally t = r.Pooled(i, j);
      row.push_back(fmt::format("{}/{}/{}", t.win, t.standoff, t.lose));
    }
    rows.push_back(row);
  }
  out += heading("Cross-play pooled over the cells: red's win / standoff / lose");
  out += table(header, rows);
  return out;
}

std::string Base64(const std::string& bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t k = 0;
  for (; k + 2 < bytes.size(); k += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[k]) << 16) | (static_cast<unsigned char>(bytes[k + 1]) << 8) |
                       static_cast<unsigned char>(bytes[k + 2]);
    out += {kDigits[v >> 18], kDigits[(v >> 12) & 63], kDigits[(v >> 6) & 63], kDigits[v & 63]};
  }
  if (k < bytes.size()) {
    const bool two = k + 1 < bytes.size();
    const unsigned v =
        (static_cast<unsigned char>(bytes[k]) << 16) | (two ? static_cast<unsigned char>(bytes[k + 1]) << 8 : 0);
    out += {kDigits[v >> 18], kDigits[(v >> 12) & 63], two ? kDigits[(v >> 6) & 63] : '=', '='};
  }
  return out;
}

void WriteReport(const Report& r, const LadderOptions& o) {
  io::WriteFileAtomically(o.out / "ladder.json", LadderJson(r, o));
  const std::string md =
      "# Wingman ladder\n\n" + Tables(r, o, false) +
      "\nThe heat map (`heatmap.png`) shows red's mean score of each pairing pooled over the cells.\n";
  io::WriteFileAtomically(o.out / "ladder.md", md);
  // the plot last: without gnuplot the tables above are kept
  const std::vector<int> order = r.ByRating();
  std::vector<std::string> labels;
  for (int i : order) labels.push_back(r.policies[i].name);
  std::vector<std::vector<double>> scores;
  for (int i : order) {
    std::vector<double> row;
    for (int j : order) {
      const ladder::Tally t = r.Pooled(i, j);
      row.push_back(i == j || t.episodes() == 0 ? std::nan("") : (t.win + 0.5 * t.standoff) / t.episodes());
    }
    scores.push_back(row);
  }
  io::PlotHeatmap(o.out / "heatmap.png", "Red's mean score, pooled over the cells (1: every episode won)", "red",
                  "blue", labels, labels, scores);
  const std::string page =
      "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>Wingman ladder</title>\n"
      "<style>body{font-family:sans-serif;margin:2em;max-width:80em}table{border-collapse:collapse;"
      "margin:1em 0}td,th{border:1px solid #ccc;padding:.3em .6em;text-align:right}"
      "td:first-child,th:first-child{text-align:left}</style></head><body>\n"
      "<h1>Wingman ladder</h1>\n" +
      Tables(r, o, true) + "<h2>Heat map</h2>\n<img alt=\"red's mean score\" src=\"data:image/png;base64," +
      Base64(io::ReadFile(o.out / "heatmap.png")) + "\">\n</body></html>\n";
  io::WriteFileAtomically(o.out / "ladder.html", page);
}

}  // namespace

Command DeclareLadderCommand(CLI::App& app, const CommandContext& context) {
  auto options = std::make_shared<LadderOptions>();
  options->command_line = context.command_line;
  options->comm = context.world;
  LadderOptions& o = *options;
  CLI::App* ladder = app.add_subcommand(
      "ladder",
      "Fly a round robin of policies on both sides; rate them by Elo with bootstrap intervals (ladder.md, "
      "ladder.json, ladder.html, heatmap.png)");
  ladder
      ->add_option("--policy", o.policies,
                   std::string("A policy of the ladder, SPEC or NAME=SPEC (repeat; one of them matrix, the anchor at "
                               "1000): ") +
                       PolicySpecHelp())
      ->required();
  ladder->add_option("--scenarios", o.scenarios, "Comma-separated NvM scenarios")
      ->delimiter(',')
      ->capture_default_str();
  ladder->add_option("--time-limits", o.time_limits_s, "Comma-separated time limits, s (each at most 3600)")
      ->delimiter(',')
      ->transform(DecimalNumber())
      ->capture_default_str();
  ladder->add_option("--episodes", o.episodes, "Episodes per pairing (red, blue) and cell")
      ->transform(DecimalInteger())
      ->capture_default_str();
  ladder->add_option("--seed", o.seed, "Episode k of every pairing flies seed + k")
      ->transform(DecimalUnsigned())
      ->capture_default_str();
  ladder->add_option("--bootstrap", o.bootstrap, "Bootstrap resamples of the 95 % intervals")
      ->transform(DecimalInteger())
      ->capture_default_str();
  ladder->add_option("--jobs", o.jobs, "Worker threads (0: one per core; at most 256)")
      ->transform(DecimalInteger())
      ->capture_default_str();
  ladder->add_option("--out", o.out, "Output directory")->capture_default_str();
  ladder->add_option("--config", o.config, "TOML settings file");
  ladder->add_option("--set", o.overrides, "Override one setting: section.key=value (repeatable)");
  CLI::Option* resume =
      ladder->add_flag("--resume", o.resume, "Continue an interrupted ladder: finished pairings are not flown again");
  ladder->add_flag("--force", o.force, kForceHelp)->excludes(resume);
  dist::Communicator* world = context.world;
  return {ladder, true, [options, world] {
            return ReportErrors(
                "ladder", [&] { return Ladder(*options); }, *world);
          }};
}

std::vector<LadderPolicy> ParseLadderPolicies(const std::vector<std::string>& entries) {
  if (entries.size() < 2)
    throw UsageError(fmt::format("--policy: expected at least two policies (one of them `{}`, the anchor), got {}",
                                 kAnchorSpec, entries.size()));
  std::vector<LadderPolicy> policies;
  std::set<std::string> names;
  bool anchored = false;
  for (const std::string& entry : entries) {
    const std::size_t eq = entry.find('=');
    LadderPolicy p =
        eq == std::string::npos ? LadderPolicy{entry, entry} : LadderPolicy{entry.substr(0, eq), entry.substr(eq + 1)};
    if (p.name.empty() || p.spec.empty())
      throw UsageError(fmt::format("--policy '{}': expected SPEC or NAME=SPEC, both non-empty", entry));
    if (p.name.find_first_of("\t\n|") != std::string::npos)
      throw UsageError(fmt::format("--policy '{}': a name may not hold a tab, a newline or '|'", entry));
    ParsePolicySpec(p.spec, "--policy");  // throws UsageError naming the choices
    if (!names.insert(p.name).second)
      throw UsageError(fmt::format("--policy '{}': the name {} is used twice (give one NAME=SPEC)", entry, p.name));
    anchored = anchored || p.spec == kAnchorSpec;
    policies.push_back(p);
  }
  if (!anchored)
    throw UsageError(fmt::format("--policy: the ratings are anchored at `{}` = {:.0f}: add --policy {}", kAnchorSpec,
                                 kAnchorRating, kAnchorSpec));
  return policies;
}

int Ladder(const LadderOptions& o) {
  const std::vector<LadderPolicy> policies = ParseLadderPolicies(o.policies);
  CheckOptions(o);
  const std::vector<Cell> cells = Cells(o);
  const config::Settings settings = ResolveSettings(o.config, o.overrides);
  for (const LadderPolicy& p : policies)
    MakePolicy(p.spec, "--policy");  // a missing or bad model file fails now, before the folder
  dist::Communicator& comm = o.comm != nullptr ? *o.comm : dist::Local();
  const ordered_json identity = Identity(policies, cells, o, settings);
  std::optional<io::RunFolder> folder;
  std::string state;  // the earlier run's progress, validated on rank 0, then sent to every rank
  if (comm.root()) {
    folder = ClaimOutputFolder(o.out, {"ladder", o.command_line, true, o.resume, o.force});
    const fs::path path = o.out / kStateFile;
    if (o.resume && fs::exists(path)) {
      state = io::ReadFile(path);
      ParseProgress(state, identity, cells.size(), path.string());
    }
  }
  comm.Broadcast(state);  // every rank flies the same pairings
  Progress done = ParseProgress(state, identity, cells.size(), (o.out / kStateFile).string());

  const int n = static_cast<int>(policies.size());
  const int pairings = n * (n - 1);
  const int flown_before = static_cast<int>(done.size());
  int flown = 0;
  spdlog::info("ladder: {} policies, {} pairings of {} cell(s) x {} episodes; {} finished earlier", n, pairings,
               cells.size(), o.episodes, flown_before);
  const auto started = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j || done.count(Key(policies[i], policies[j])) > 0) continue;
      EvalOptions e = PairingOptions(o);
      e.red = policies[i].spec;
      e.blue = policies[j].spec;
      const std::vector<EvalRow> rows = Evaluate(e, settings);
      ++flown;
      if (!comm.root()) continue;
      std::vector<ladder::Tally> tallies;
      for (const EvalRow& row : rows) tallies.push_back({row.win, row.standoff, row.lose});
      done[Key(policies[i], policies[j])] = tallies;
      io::WriteFileAtomically(o.out / kStateFile, StateJson(identity, policies, done));
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      const int left = pairings - static_cast<int>(done.size());
      std::string cells_text;
      for (const EvalRow& row : rows) cells_text += fmt::format(" {}/{}/{}", row.win, row.standoff, row.lose);
      spdlog::info("ladder: {}/{} {} (red) vs {} (blue):{}; ETA {:.0f} s", done.size(), pairings, policies[i].name,
                   policies[j].name, cells_text, elapsed / flown * left);
    }
  }
  if (!comm.root()) return 0;
  Report r;
  r.policies = policies;
  r.cells = cells;
  r.results = Results(policies, cells.size(), done);
  ladder::FitOptions fit;
  fit.anchor = static_cast<int>(
      std::find_if(policies.begin(), policies.end(), [](const LadderPolicy& p) { return p.spec == kAnchorSpec; }) -
      policies.begin());
  fit.anchor_rating = kAnchorRating;
  for (std::size_t c = 0; c < cells.size(); ++c)
    r.per_cell.push_back(ladder::FitWithIntervals(std::span(&r.results[c], 1), fit, o.bootstrap, o.seed + c));
  r.pooled = ladder::FitWithIntervals(r.results, fit, o.bootstrap, o.seed + cells.size());
  WriteReport(r, o);
  io::WriteFileAtomically(o.out / "config.toml", config::ToToml(settings));
  folder->Finish("finished");
  std::fputs(("# Wingman ladder\n\n" + Tables(r, o, false)).c_str(), stdout);
  spdlog::info("ladder: wrote ladder.md, ladder.json, ladder.html, heatmap.png and pairings.json to {}",
               o.out.string());
  return 0;
}

}  // namespace wingman::cli
