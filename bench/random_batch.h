// A replay batch of random transitions (unit importance weights) for the learner benchmarks.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rl/replay.h"
#include "sim/actions.h"
#include "sim/observation.h"
#include "sim/rng.h"

namespace wingman::rl {

inline Batch RandomBatch(std::size_t n, std::uint64_t seed = 1) {
  Batch b;
  sim::Rng rng(seed);
  for (std::size_t i = 0; i < n; ++i) {
    b.indices.push_back(i);
    b.generations.push_back(i + 1);
    for (int k = 0; k < sim::kObservationSize; ++k) {
      b.obs.push_back(static_cast<float>(rng.Uniform(-1, 1)));
      b.next_obs.push_back(static_cast<float>(rng.Uniform(-1, 1)));
    }
    b.actions.push_back(static_cast<std::int64_t>(rng.UniformInt(sim::kActionCount)));
    b.rewards.push_back(static_cast<float>(rng.Uniform(-1, 1)));
    b.terminals.push_back(0.0f);
    b.weights.push_back(1.0f);
  }
  return b;
}

}  // namespace wingman::rl
