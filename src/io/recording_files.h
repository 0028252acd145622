// The files every recorded engagement gets, from `wingman simulate`, `wingman eval`
// and the Python package alike.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "io/replay_html.h"
#include "sim/model.h"
#include "sim/recording.h"

namespace wingman::io {

/// "3v2: red team vs blue matrix, seed 9001, 300 s": the title of a replay.
std::string ReplayTitle(const std::string& scenario, const std::string& red, const std::string& blue,
                        std::uint64_t seed, double time_limit_s);

/// Writes summary.json, trajectory.csv, replay.acmi and replay.html into `dir`
/// (created if missing), each atomically. Returns the replay's viewer data
/// (ReplayDataJson), for pages that hold several.
std::string WriteRecordingFiles(const std::filesystem::path& dir, const sim::Recording& recording,
                                const sim::Model& model, const ReplayInfo& info);

}  // namespace wingman::io
