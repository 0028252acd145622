#include "io/summary_json.h"

#include <cassert>

#include <nlohmann/json.hpp>

namespace wingman::io {

std::string SummaryJson(const sim::Recording& recording) {
  auto uav_name = [&](int id) -> const std::string& {
    assert(id >= 0 && static_cast<std::size_t>(id) < recording.uavs.size());
    return recording.uavs[static_cast<std::size_t>(id)].name;
  };
  nlohmann::ordered_json events = nlohmann::ordered_json::array();
  for (const sim::Event& event : recording.events) {
    nlohmann::ordered_json entry;
    entry["t_s"] = event.t_s;
    entry["kind"] = std::string(sim::EventKindName(event.kind));
    entry["by"] = event.by < 0 ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(uav_name(event.by));
    entry["target"] = uav_name(event.target);
    events.push_back(std::move(entry));
  }
  nlohmann::ordered_json summary;
  summary["scenario"] = recording.scenario;
  summary["seed"] = recording.seed;
  summary["time_limit_s"] = recording.time_limit_s;
  summary["outcome"] = std::string(sim::OutcomeName(recording.outcome));
  summary["duration_s"] = recording.duration_s;
  summary["events"] = std::move(events);
  return summary.dump(2) + "\n";
}

}  // namespace wingman::io
