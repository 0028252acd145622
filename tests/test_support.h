// Shared helpers for the test suites.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include "sim/model.h"
#include "sim/types.h"

namespace wingman::testing {

inline constexpr double kPi = std::numbers::pi;
inline double Deg(double degrees) { return degrees * kPi / 180.0; }

/// Level flight at `z_m`, `v_mps`, heading `psi_rad`, at (x, y).
inline sim::UavState Level(double x_m, double y_m, double z_m, double psi_rad, double v_mps = 200.0) {
  sim::UavState s;
  s.x_m = x_m;
  s.y_m = y_m;
  s.z_m = z_m;
  s.v_mps = v_mps;
  s.psi_rad = psi_rad;
  return s;
}

/// A 2v2 start (reds 0-1, blues 2-3): red1 sits 1 km behind blue3, a tail chase;
/// red0 faces blue2 head-on 15 km away.
inline std::vector<sim::UavState> TwoVersusTwoStart() {
  return {Level(0, 0, 7000, 0), Level(5000, 0, 7000, 0), Level(0, 15000, 7000, kPi), Level(5000, 1000, 7000, 0)};
}

/// A 2v2 start (reds 0-1, blues 2-3): blue2 flies 1 500 m behind red0 with its nose
/// on it; blue3 sits at (5 000 m, `blue3_y_m`) heading `blue3_heading` (by default
/// 1 km ahead of red1, flying away: a tail chase for red1).
inline std::vector<sim::UavState> BlueOnRedZerosTailStart(double blue3_y_m = 1000, double blue3_heading = 0) {
  return {Level(0, 0, 7000, 0), Level(5000, 0, 7000, 0), Level(0, -1500, 7000, 0),
          Level(5000, blue3_y_m, 7000, blue3_heading)};
}

/// A 3v2 start (reds 0-2, blues 3-4): blue3 is right ahead of red0 and red1; red2
/// is far off to the east, nearest to blue4.
inline std::vector<sim::UavState> ThreeVersusTwoStart() {
  return {Level(0, 0, 7000, 0), Level(1000, 0, 7000, 0), Level(20000, 0, 7000, kPi), Level(500, 3000, 7000, 0),
          Level(20000, -8000, 7000, kPi)};
}

/// Specific energy: altitude plus kinetic height, m.
inline double EnergyHeight(const sim::UavState& s, double g = 9.81) { return s.z_m + s.v_mps * s.v_mps / (2.0 * g); }

}  // namespace wingman::testing
