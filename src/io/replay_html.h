// replay.html and report.html: self-contained pages that show recorded
// engagements in the browser viewer (src/io/viewer_bundle.h), offline.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "sim/model.h"
#include "sim/recording.h"

namespace wingman::io {

/// What a replay shows beside the recording itself.
struct ReplayInfo {
  std::string name;        // identifies the replay within a page, e.g. "3v2"
  std::string title;       // e.g. "3v2: team+shield vs matrix, seed 9001, 300 s"
  std::string red_policy;  // the specs that flew, as given
  std::string blue_policy;
};

/// The recording as the viewer's JSON document (format "wingman-replay", version 1):
/// every frame's state by UAV in columns (positions and speeds to 0.1, angles to
/// 1e-5 rad), the policies' labels at each decision, the series and the events,
/// the airspace and the interception zone from `model`. Every '<' is written as
/// \u003c, so the text can sit inside a <script> element whatever the names hold.
std::string ReplayDataJson(const sim::Recording& recording, const sim::Model& model, const ReplayInfo& info);

/// A page holding `report_html` (trusted HTML, may be empty) above the viewer of
/// every replay in `replays_json` (documents from ReplayDataJson), with the
/// viewer script inlined: it opens from disk with no network.
std::string ViewerPage(std::string_view title, std::string_view report_html,
                       const std::vector<std::string>& replays_json);

}  // namespace wingman::io
