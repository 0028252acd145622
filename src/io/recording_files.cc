#include "io/recording_files.h"

#include <fmt/format.h>

#include "io/acmi_writer.h"
#include "io/atomic_file.h"
#include "io/summary_json.h"
#include "io/trajectory_csv.h"

namespace wingman::io {

std::string ReplayTitle(const std::string& scenario, const std::string& red, const std::string& blue,
                        std::uint64_t seed, double time_limit_s) {
  return fmt::format("{}: red {} vs blue {}, seed {}, {:g} s", scenario, red, blue, seed, time_limit_s);
}

std::string WriteRecordingFiles(const std::filesystem::path& dir, const sim::Recording& recording,
                                const sim::Model& model, const ReplayInfo& info) {
  EnsureDirectory(dir);
  WriteFileAtomically(dir / "summary.json", SummaryJson(recording));
  WriteFileAtomically(dir / "trajectory.csv", TrajectoryCsv(recording));
  WriteFileAtomically(dir / "replay.acmi", AcmiReplay(recording));
  std::string json = ReplayDataJson(recording, model, info);
  WriteFileAtomically(dir / "replay.html", ViewerPage(info.title, "", {json}));
  return json;
}

}  // namespace wingman::io
