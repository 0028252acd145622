// One decision step of the agent environment that the Python package wraps
// (rl::AgentEnv): the C++ figure beside bench/python_env_bench.py's Python ones.
// Run: build/bench/wingman_env_bench
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "rl/agent_env.h"
#include "sim/matrix_game.h"
#include "sim/scripted.h"

namespace wingman::rl {
namespace {

// A 1v1 pursuit duel against `Blue` (straight: what DuelEnv and VectorEnv step in
// the Python bench; matrix: its one-step rollouts dominate), restarting when an
// episode ends; counts decision steps.
template <typename Blue>
void BM_DuelStep(benchmark::State& state) {
  const sim::Model model;
  AgentEnvConfig c;
  c.fixed_role = sim::Role::kPursuit;
  AgentEnv env(model, c, std::make_unique<Blue>());
  std::uint64_t seed = 1;
  env.Reset(seed);
  const std::vector<int> action = {3};
  for (auto _ : state) {
    if (env.Step(action).done) env.Reset(++seed);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DuelStep<sim::StraightPolicy>)->Name("BM_DuelStepStraight")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DuelStep<sim::MatrixGamePolicy>)->Name("BM_DuelStepMatrix")->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace wingman::rl
