#include "sim/initialisation.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace wingman::sim {

UavState RedStart(const InitParams& init, int index) {
  UavState s;
  const int rank = (index + 1) / 2;  // 0, 1, 1, 2, 2, ...
  const double side = (index % 2 == 1) ? 1.0 : -1.0;
  s.x_m = side * rank * init.red_spacing_m;
  s.y_m = 0.0;
  s.z_m = init.red_altitude_m;
  s.v_mps = init.speed_mps;
  return s;
}

bool InVacuumZone(const InitParams& init, const UavState& s) {
  return std::abs(s.x_m) < 0.5 * init.vacuum_x_m && std::abs(s.y_m) < 0.5 * init.vacuum_y_m &&
         std::abs(s.z_m - init.red_altitude_m) < 0.5 * init.vacuum_z_m;
}

UavState DrawBlueStart(const InitParams& init, const std::vector<UavState>& placed, Rng& rng) {
  constexpr int kMaxDraws = 100000;
  for (int draw = 0; draw < kMaxDraws; ++draw) {
    UavState s;
    s.x_m = rng.Uniform(-0.5, 0.5) * init.box_x_m;
    s.y_m = rng.Uniform(-0.5, 0.5) * init.box_y_m;
    s.z_m = init.red_altitude_m + rng.Uniform(-0.5, 0.5) * init.box_z_m;
    s.v_mps = init.speed_mps;
    s.psi_rad = rng.Uniform(-std::numbers::pi, std::numbers::pi);
    if (InVacuumZone(init, s)) continue;
    bool clear = true;
    for (const UavState& other : placed) {
      const double dx = s.x_m - other.x_m, dy = s.y_m - other.y_m, dz = s.z_m - other.z_m;
      if (dx * dx + dy * dy + dz * dz < init.min_separation_m * init.min_separation_m) {
        clear = false;
        break;
      }
    }
    if (clear) return s;
  }
  throw std::runtime_error(
      "could not place a blue UAV outside the vacuum zone: "
      "the spawn box leaves no room (check the [init] box and vacuum sizes)");
}

std::vector<UavState> InitialStates(const InitParams& init, const Scenario& scenario, Rng& rng) {
  std::vector<UavState> states;
  states.reserve(scenario.red_count + scenario.blue_count);
  for (int i = 0; i < scenario.red_count; ++i) states.push_back(RedStart(init, i));
  for (int j = 0; j < scenario.blue_count; ++j) states.push_back(DrawBlueStart(init, states, rng));
  return states;
}

}  // namespace wingman::sim
