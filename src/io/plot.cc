#include "io/plot.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/atomic_file.h"

extern char** environ;

namespace wingman::io {
namespace {

constexpr std::string_view kRedRgb = "#d62728";
constexpr std::string_view kBlueRgb = "#1f77b4";

[[noreturn]] void Fail(const std::filesystem::path& png, std::string_view why) {
  throw std::runtime_error(fmt::format("cannot plot {}: {}", png.string(), why));
}

// A private directory for gnuplot's script, data and output, removed with its contents.
class TempDir {
 public:
  explicit TempDir(const std::filesystem::path& png) {
    std::error_code ec;
    const std::filesystem::path base = std::filesystem::temp_directory_path(ec);
    std::string pattern = ((ec ? std::filesystem::path("/tmp") : base) / "wingman-plot-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      Fail(png, "cannot create a temporary directory: " + std::system_category().message(errno));
    }
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::filesystem::path operator/(std::string_view name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// A gnuplot single-quoted string literal (no escapes inside; '' is a quote).
std::string Quoted(std::string_view text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\n') continue;
    out += c == '\'' ? "''" : std::string(1, c);
  }
  return out + "'";
}

// A number for a data file; gnuplot skips NaN points.
std::string Value(double value) { return std::isfinite(value) ? fmt::format("{:.9g}", value) : std::string("NaN"); }

// Terminal and output: pngcairo (antialiased) where this gnuplot has it, else png (libgd).
std::string Preamble(const TempDir& dir, int width, int height) {
  return fmt::format(
      "if (strstrt(GPVAL_TERMINALS, ' pngcairo ') > 0) {{\n"
      "  set terminal pngcairo noenhanced size {0},{1} font 'sans,10'\n"
      "}} else {{\n"
      "  set terminal png noenhanced size {0},{1}\n"
      "}}\n"
      "set output {2}\n",
      width, height, Quoted((dir / "plot.png").string()));
}

std::string LastLine(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t^") != std::string::npos) last = line;
  }
  return last;
}

// Runs gnuplot on `script` (which writes dir/plot.png) and moves the image to `png`.
void RunGnuplot(const TempDir& dir, const std::string& script, const std::filesystem::path& png) {
  const std::filesystem::path script_path = dir / "plot.gp";
  const std::filesystem::path log_path = dir / "gnuplot.log";
  WriteFileAtomically(script_path, script);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::string program = "gnuplot";
  std::string script_arg = script_path.string();
  char* argv[] = {program.data(), script_arg.data(), nullptr};
  // in a process group of its own: a Ctrl-C at the terminal (or a signal to the
  // job's group) stops the training, which saves its checkpoint, not the plot it waits for
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = 0;
  const int spawn_error = ::posix_spawnp(&pid, "gnuplot", &actions, &attributes, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (spawn_error == ENOENT) {
    Fail(png, "gnuplot not found on PATH (install gnuplot, e.g. gnuplot-nox)");
  }
  if (spawn_error != 0) {
    Fail(png, "cannot run gnuplot: " + std::system_category().message(spawn_error));
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      Fail(png, "cannot wait for gnuplot: " + std::system_category().message(errno));
    }
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string exit = WIFEXITED(status) ? fmt::format("exit status {}", WEXITSTATUS(status))
                                               : fmt::format("signal {}", WTERMSIG(status));
    const std::string last = LastLine(log_path);
    Fail(png, fmt::format("gnuplot failed ({}){}{}", exit, last.empty() ? "" : ": ", last));
  }
  std::ifstream image(dir / "plot.png", std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(image), std::istreambuf_iterator<char>()};
  if (bytes.empty()) Fail(png, "gnuplot wrote no image");
  WriteFileAtomically(png, bytes);
}

// Index of the first frame at which `uav` is no longer alive, or frames.size().
std::size_t RemovalFrame(const sim::Recording& recording, std::size_t uav) {
  bool seen_alive = false;
  for (std::size_t f = 0; f < recording.frames.size(); ++f) {
    const bool alive = recording.frames[f].alive[uav] != 0;
    if (seen_alive && !alive) return f;
    seen_alive = seen_alive || alive;
  }
  return recording.frames.size();
}

std::string KmPoint(const sim::UavState& s) {
  return fmt::format("{} {} {}", Value(s.x_m / 1000.0), Value(s.y_m / 1000.0), Value(s.z_m / 1000.0));
}

}  // namespace

void PlotTracks3d(const sim::Recording& recording, const std::filesystem::path& png_path) {
  const std::size_t n = recording.uavs.size();
  if (recording.frames.empty() || n == 0) Fail(png_path, "the recording has no frames to draw");
  const TempDir dir(png_path);

  // tracks.dat: one block per drawn UAV (alive frames and its removal frame), in km.
  std::string tracks, starts, hits;
  std::vector<std::string> plots;
  int block = 0;
  int teammates[2] = {0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t removal = RemovalFrame(recording, i);
    std::string points;
    for (std::size_t f = 0; f < recording.frames.size() && f <= removal; ++f) {
      const sim::Frame& frame = recording.frames[f];
      assert(frame.states.size() == n && frame.alive.size() == n);
      if (frame.alive[i] != 0 || f == removal) points += KmPoint(frame.states[i]) + "\n";
    }
    if (points.empty()) continue;
    const sim::RecordedUav& uav = recording.uavs[i];
    const bool red = uav.team == sim::Team::kRed;
    tracks += points + "\n\n";
    starts += fmt::format("{} 0x{}\n", points.substr(0, points.find('\n')), (red ? kRedRgb : kBlueRgb).substr(1));
    plots.push_back(fmt::format("{} index {} using 1:2:3 with lines lw 2 dt {} lc rgb '{}' title {}",
                                Quoted((dir / "tracks.dat").string()), block++, 1 + teammates[red ? 0 : 1]++ % 4,
                                red ? kRedRgb : kBlueRgb, Quoted(uav.name)));
  }
  // interceptions: where the target was when it was removed.
  for (const sim::Event& event : recording.events) {
    if (event.kind != sim::EventKind::kInterception || event.target < 0) continue;
    const auto target = static_cast<std::size_t>(event.target);
    const std::size_t f = std::min(RemovalFrame(recording, target), recording.frames.size() - 1);
    const std::string by = event.by >= 0 ? recording.uavs[static_cast<std::size_t>(event.by)].name : "?";
    hits +=
        fmt::format("{} \"{} > {}\"\n", KmPoint(recording.frames[f].states[target]), by, recording.uavs[target].name);
  }
  if (plots.empty()) Fail(png_path, "no UAV is ever alive in the recording");
  WriteFileAtomically(dir / "tracks.dat", tracks);
  WriteFileAtomically(dir / "starts.dat", starts);
  // start points: a dot in the team colour inside a black ring (the legend entry).
  const std::string starts_file = Quoted((dir / "starts.dat").string());
  plots.push_back(fmt::format("{} using 1:2:3:4 with points pt 7 ps 1.5 lc rgb variable notitle", starts_file));
  plots.push_back(
      fmt::format("{} using 1:2:3 with points pt 6 ps 1.8 lw 1.5 lc rgb 'black' title 'start'", starts_file));
  if (!hits.empty()) {
    WriteFileAtomically(dir / "hits.dat", hits);
    const std::string file = Quoted((dir / "hits.dat").string());
    plots.push_back(fmt::format("{} using 1:2:3 with points pt 3 ps 3 lw 2 lc rgb 'black' title 'interception'", file));
    plots.push_back(fmt::format("{} using 1:2:3:4 with labels offset char 1,1 notitle", file));
  }

  const bool has_series = !recording.series_names.empty() && !recording.series_values.empty();
  std::string script = Preamble(dir, 1000, has_series ? 1150 : 800);
  script += fmt::format("set title {}\n",
                        Quoted(fmt::format("Wingman {}, seed {}: {} after {:.1f} s", recording.scenario, recording.seed,
                                           sim::OutcomeName(recording.outcome), recording.duration_s)));
  script +=
      "set xlabel 'x east (km)'\n"
      "set ylabel 'y north (km)'\n"
      "set zlabel 'z up (km)' rotate parallel\n"
      "set view 60,30\n"
      "set ticslevel 0\n"
      "set grid\n"
      "set key outside right top\n";
  if (has_series) script += "set multiplot\nset origin 0,0.35\nset size 1,0.65\n";
  script += fmt::format("splot {}\n", fmt::join(plots, ", \\\n  "));

  if (has_series) {
    // series.dat: time of decision frame k, then that frame's series values.
    std::string rows;
    std::size_t k = 0;
    for (const sim::Frame& frame : recording.frames) {
      if (!frame.decision || k == recording.series_values.size()) continue;
      const std::vector<double>& values = recording.series_values[k++];
      assert(values.size() == recording.series_names.size());
      rows += Value(frame.t_s);
      for (const double v : values) rows += " " + Value(v);
      rows += "\n";
    }
    WriteFileAtomically(dir / "series.dat", rows);
    std::vector<std::string> lines;
    for (std::size_t s = 0; s < recording.series_names.size(); ++s) {
      lines.push_back(fmt::format("{} using 1:{} with lines lw 2 title {}", Quoted((dir / "series.dat").string()),
                                  s + 2, Quoted(recording.series_names[s])));
    }
    script += fmt::format(
        "set origin 0,0\nset size 1,0.35\nunset title\nset xlabel 'time (s)'\nset ylabel 'reward'\n"
        "set key outside right top\nplot {}\nunset multiplot\n",
        fmt::join(lines, ", \\\n  "));
  }
  RunGnuplot(dir, script, png_path);
}

void PlotSeries(const std::filesystem::path& png_path, std::string_view title, std::string_view xlabel,
                std::string_view ylabel, const std::vector<std::string>& names,
                const std::vector<std::vector<std::pair<double, double>>>& series) {
  assert(names.size() == series.size());
  const TempDir dir(png_path);
  std::string data;
  std::vector<std::string> lines;
  for (std::size_t s = 0; s < series.size(); ++s) {
    if (series[s].empty()) continue;  // gnuplot rejects an empty block
    for (const auto& [x, y] : series[s]) data += Value(x) + " " + Value(y) + "\n";
    data += "\n\n";
    lines.push_back(fmt::format("{} index {} using 1:2 with lines lw 2 title {}", Quoted((dir / "series.dat").string()),
                                lines.size(), Quoted(names[s])));
  }
  std::string script = Preamble(dir, 1000, 600);
  script += fmt::format("set title {}\nset xlabel {}\nset ylabel {}\nset grid\nset key outside right top\n",
                        Quoted(title), Quoted(xlabel), Quoted(ylabel));
  if (lines.empty()) {
    script += "set label 'no data' at graph 0.5,0.5 center\nplot [0:1][0:1] NaN notitle\n";
  } else {
    WriteFileAtomically(dir / "series.dat", data);
    script += fmt::format("plot {}\n", fmt::join(lines, ", \\\n  "));
  }
  RunGnuplot(dir, script, png_path);
}

void PlotHeatmap(const std::filesystem::path& png_path, std::string_view title, std::string_view row_axis,
                 std::string_view column_axis, const std::vector<std::string>& row_labels,
                 const std::vector<std::string>& column_labels, const std::vector<std::vector<double>>& values) {
  assert(values.size() == row_labels.size());
  const TempDir dir(png_path);
  const int rows = static_cast<int>(row_labels.size()), columns = static_cast<int>(column_labels.size());
  // one line per cell: column, row (the first at the top), value
  std::string data;
  for (int r = 0; r < rows; ++r) {
    assert(values[r].size() == column_labels.size());
    for (int c = 0; c < columns; ++c) data += fmt::format("{} {} {}\n", c, rows - 1 - r, Value(values[r][c]));
  }
  WriteFileAtomically(dir / "cells.dat", data);
  std::vector<std::string> xtics, ytics;
  for (int c = 0; c < columns; ++c) xtics.push_back(fmt::format("{} {}", Quoted(column_labels[c]), c));
  for (int r = 0; r < rows; ++r) ytics.push_back(fmt::format("{} {}", Quoted(row_labels[r]), rows - 1 - r));
  const int size = std::clamp(120 + 70 * std::max(rows, columns), 500, 1600);
  std::string script = Preamble(dir, size + 200, size);
  script += fmt::format(
      "set title {}\nset xlabel {}\nset ylabel {}\nunset key\n"
      "set xrange [-0.5:{}]\nset yrange [-0.5:{}]\nset xtics ({}) rotate by 35 right\nset ytics ({})\n"
      "set cbrange [0:1]\nset palette defined (0 '#1f77b4', 0.5 '#f7f7f7', 1 '#d62728')\n"
      "set datafile missing 'NaN'\n"
      "set style fill solid 1.0 noborder\n"
      "plot {} using 1:2:(0.5):(0.5):3 with boxxyerror fc palette, '' using 1:2:(sprintf('%.2f', $3)) with labels "
      "font ',9'\n",
      Quoted(title), Quoted(column_axis), Quoted(row_axis), columns - 0.5, rows - 0.5, fmt::join(xtics, ", "),
      fmt::join(ytics, ", "), Quoted((dir / "cells.dat").string()));
  RunGnuplot(dir, script, png_path);
}

}  // namespace wingman::io
