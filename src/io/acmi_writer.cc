#include "io/acmi_writer.h"

#include <cassert>
#include <cmath>
#include <iterator>
#include <numbers>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace wingman::io {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr unsigned kFirstObjectId = 0x101;  // object 0 is the global object

// Fixed decimals with trailing zeros dropped ("12.5", "0"): compact and exact
// enough (1e-7 deg is about 1 cm).
std::string Number(double value, int decimals) {
  std::string s = fmt::format("{:.{}f}", value, decimals);
  if (s.find('.') != std::string::npos) {
    s.erase(s.find_last_not_of('0') + 1);
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

// A text property value: commas escaped with a backslash (ACMI 2.2), line breaks
// (which would end the line) replaced by spaces.
std::string Text(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == ',') out.push_back('\\');
    out.push_back(c == '\n' || c == '\r' ? ' ' : c);
  }
  return out;
}

std::string ObjectId(std::size_t uav) { return fmt::format("{:x}", kFirstObjectId + uav); }

std::string Transform(const sim::UavState& s, const sim::Controls& c) {
  const LonLatOffset offset = LocalToLonLatOffset(s.x_m, s.y_m);
  double yaw_deg = std::fmod(s.psi_rad * kRadToDeg, 360.0);
  if (yaw_deg < 0.0) yaw_deg += 360.0;
  return fmt::format("T={}|{}|{}|{}|{}|{}", Number(offset.lon_deg, 7), Number(offset.lat_deg, 7), Number(s.z_m, 2),
                     Number(c.phi_rad * kRadToDeg, 3), Number(s.gamma_rad * kRadToDeg, 3), Number(yaw_deg, 3));
}

// Event text of the removal of `uav`, from the first event that names it.
std::string RemovalText(const sim::Recording& recording, std::size_t uav) {
  const std::string& name = recording.uavs[uav].name;
  for (const sim::Event& event : recording.events) {
    if (event.target != static_cast<int>(uav)) continue;
    const std::string other = event.by >= 0 ? recording.uavs[static_cast<std::size_t>(event.by)].name : "?";
    switch (event.kind) {
      case sim::EventKind::kInterception:
        return fmt::format("{} intercepted by {}", name, other);
      case sim::EventKind::kCollision:
        return fmt::format("{} collided with {}", name, other);
      case sim::EventKind::kOutOfBounds:
        return fmt::format("{} left the airspace", name);
    }
  }
  return name + " removed";
}

}  // namespace

LonLatOffset LocalToLonLatOffset(double x_m, double y_m) {
  const double cos_lat = std::cos(kAcmiReferenceLatitudeDeg / kRadToDeg);
  return {.lon_deg = x_m / (kEarthRadiusM * cos_lat) * kRadToDeg, .lat_deg = y_m / kEarthRadiusM * kRadToDeg};
}

std::string AcmiReplay(const sim::Recording& recording) {
  const std::size_t n = recording.uavs.size();
  std::string out;
  auto line = [&out]<typename... Args>(fmt::format_string<Args...> format, Args&&... args) {
    fmt::format_to(std::back_inserter(out), format, std::forward<Args>(args)...);
    out.push_back('\n');
  };
  line("FileType=text/acmi/tacview");
  line("FileVersion=2.2");
  line("0,ReferenceTime=2000-01-01T00:00:00Z");
  line("0,ReferenceLongitude={}", Number(kAcmiReferenceLongitudeDeg, 7));
  line("0,ReferenceLatitude={}", Number(kAcmiReferenceLatitudeDeg, 7));
  line("0,DataSource=Wingman");
  line("0,Title={}", Text(fmt::format("Wingman {} seed {}", recording.scenario, recording.seed)));

  enum class Shown { kNotYet, kLive, kRemoved };
  std::vector<Shown> shown(n, Shown::kNotYet);
  for (const sim::Frame& frame : recording.frames) {
    assert(frame.states.size() == n && frame.controls.size() == n && frame.alive.size() == n);
    line("#{}", Number(frame.t_s, 6));
    for (std::size_t i = 0; i < n; ++i) {
      const bool alive = frame.alive[i] != 0;
      if (shown[i] == Shown::kRemoved || (!alive && shown[i] == Shown::kNotYet)) continue;
      const std::string id = ObjectId(i);
      const std::string transform = Transform(frame.states[i], frame.controls[i]);
      if (shown[i] == Shown::kNotYet) {
        const sim::RecordedUav& uav = recording.uavs[i];
        const std::string_view color = uav.team == sim::Team::kRed ? "Red" : "Blue";
        line("{},{},Name={},Type=Air+FixedWing,Color={},Coalition={},CallSign={}", id, transform, Text(uav.name), color,
             color, Text(uav.name));
        shown[i] = Shown::kLive;
      } else {
        line("{},{}", id, transform);
      }
      if (!alive) {
        line("0,Event=Destroyed|{}|{}", id, Text(RemovalText(recording, i)));
        line("-{}", id);
        shown[i] = Shown::kRemoved;
      }
    }
  }
  return out;
}

}  // namespace wingman::io
