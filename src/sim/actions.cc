#include "sim/actions.h"

#include <cassert>
#include <cmath>

namespace wingman::sim {

namespace {

constexpr double kTurnLoad = 5.0;  // level turns and climbs pull 5 g
constexpr double kDiveLoad = -2.0;
constexpr std::array<double, 3> kThrottleNx = {-1.0, 0.0, 2.0};

struct Table {
  std::array<Controls, kActionCount> controls;
  Table() {
    // a level turn at n_z needs cos(phi) = 1/n_z so the lift's vertical part is 1 g
    const double level_bank = std::acos(1.0 / kTurnLoad);
    const std::array<Controls, 5> directions = {{
        {0.0, 1.0, 0.0},                // straight
        {0.0, kTurnLoad, 0.0},          // climb
        {0.0, kDiveLoad, 0.0},          // dive
        {0.0, kTurnLoad, -level_bank},  // left: negative roll turns counter-clockwise
        {0.0, kTurnLoad, level_bank},   // right
    }};
    for (int d = 0; d < 5; ++d) {
      for (int t = 0; t < 3; ++t) {
        Controls c = directions[d];
        c.nx = kThrottleNx[t];
        controls[3 * d + t] = c;
      }
    }
  }
};

const Table& ActionTable() {
  static const Table table;
  return table;
}

constexpr std::array<std::string_view, kActionCount> kNames = {
    "straight/decelerate", "straight/hold",   "straight/accelerate", "climb/decelerate", "climb/hold",
    "climb/accelerate",    "dive/decelerate", "dive/hold",           "dive/accelerate",  "left/decelerate",
    "left/hold",           "left/accelerate", "right/decelerate",    "right/hold",       "right/accelerate",
};

}  // namespace

Controls ActionControls(int a) {
  assert(a >= 0 && a < kActionCount);
  return ActionTable().controls[a];
}

std::string_view ActionName(int a) {
  assert(a >= 0 && a < kActionCount);
  return kNames[a];
}

}  // namespace wingman::sim
