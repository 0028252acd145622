#include "io/trajectory_csv.h"

#include <cassert>
#include <iterator>
#include <vector>

#include <fmt/format.h>

namespace wingman::io {

std::string TrajectoryCsv(const sim::Recording& recording) {
  const std::size_t n = recording.uavs.size();
  std::string out;
  out.append(kTrajectoryCsvHeader);
  out.push_back('\n');
  std::vector<bool> removal_written(n, false);
  for (std::size_t f = 0; f < recording.frames.size(); ++f) {
    const sim::Frame& frame = recording.frames[f];
    if (!frame.decision && f + 1 != recording.frames.size()) continue;
    assert(frame.states.size() == n && frame.controls.size() == n && frame.alive.size() == n);
    for (std::size_t i = 0; i < n; ++i) {
      const bool alive = frame.alive[i] != 0;
      if (!alive) {
        if (removal_written[i]) continue;
        removal_written[i] = true;
      }
      const sim::UavState& s = frame.states[i];
      const sim::Controls& c = frame.controls[i];
      fmt::format_to(std::back_inserter(out),
                     "{:.6f},{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", frame.t_s,
                     recording.uavs[i].name, sim::TeamName(recording.uavs[i].team), s.x_m, s.y_m, s.z_m, s.v_mps,
                     s.gamma_rad, s.psi_rad, c.nx, c.nz, c.phi_rad, alive ? 1 : 0);
    }
  }
  return out;
}

}  // namespace wingman::io
