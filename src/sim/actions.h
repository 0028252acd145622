// The 15 discrete manoeuvres (paper IV-B, Fig. 4, whose content is lost):
// 5 directions x 3 throttle settings. Action a = 3 * direction + throttle.
#pragma once

#include <array>
#include <string_view>

#include "sim/types.h"

namespace wingman::sim {

inline constexpr int kActionCount = 15;

enum class Direction { kStraight = 0, kClimb = 1, kDive = 2, kLeft = 3, kRight = 4 };
enum class Throttle { kDecelerate = 0, kHold = 1, kAccelerate = 2 };

inline constexpr int ActionIndex(Direction d, Throttle t) { return 3 * static_cast<int>(d) + static_cast<int>(t); }

/// The (n_x, n_z, phi) of action `a`, 0 <= a < kActionCount.
Controls ActionControls(int a);

/// A readable name, e.g. "left/accelerate".
std::string_view ActionName(int a);

}  // namespace wingman::sim
