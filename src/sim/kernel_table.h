// Internal to the SIMD kernels (sim/rollout_kernels.h): one instruction set's kernel table,
// made from the lanes' templates by the translation unit compiled for that set.
#pragma once

#include "sim/event_lanes.h"
#include "sim/rollout_lanes.h"
#include "sim/shaping_lanes.h"

namespace wingman::sim::rollout_lanes {

template <typename L>
constexpr KernelTable MakeKernelTable() {
  return {Lanes<L>::Rollout, ShapingLanes<L>::Row, EventLanes<L>::Row, EventLanes<L>::Column,
          EventLanes<L>::InterceptsLanes};
}

}  // namespace wingman::sim::rollout_lanes
