// PNG plots drawn by gnuplot (run as an external program; never linked).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/recording.h"

namespace wingman::io {

/// Draws the 3-D tracks of the recording (red team red, blue team blue, start
/// points and interceptions marked and labelled) into `png_path`; when the
/// recording carries per-decision series, a second panel below plots them
/// against time (the real-time reward curve). The PNG is replaced atomically.
/// Throws std::runtime_error with a one-line message if gnuplot is missing or
/// fails, or the PNG cannot be written.
void PlotTracks3d(const sim::Recording& recording, const std::filesystem::path& png_path);

/// Draws one line per named series of (x, y) points into `png_path` (e.g.
/// training reward curves); `names` and `series` have the same length. Errors
/// as for PlotTracks3d.
void PlotSeries(const std::filesystem::path& png_path, std::string_view title, std::string_view xlabel,
                std::string_view ylabel, const std::vector<std::string>& names,
                const std::vector<std::vector<std::pair<double, double>>>& series);

/// Draws `values` (rows by columns, each in [0, 1]; NaN: no data, left blank) as a
/// heat map with each cell's value printed in it, the rows labelled top to bottom.
/// Errors as for PlotTracks3d.
void PlotHeatmap(const std::filesystem::path& png_path, std::string_view title, std::string_view row_axis,
                 std::string_view column_axis, const std::vector<std::string>& row_labels,
                 const std::vector<std::string>& column_labels, const std::vector<std::vector<double>>& values);

}  // namespace wingman::io
