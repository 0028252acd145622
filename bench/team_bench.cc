// Role and target allocation speed (paper Table I's rule at any N v M).
// Run: build/bench/wingman_team_bench (figures quoted in docs/MODEL.md come from here).
#include <benchmark/benchmark.h>

#include "sim/engagement.h"
#include "team/allocation.h"

namespace wingman::team {
namespace {

// One allocation for the red team of an N v N engagement at its start.
void BM_Allocate(benchmark::State& state) {
  const sim::Model model;
  const int n = static_cast<int>(state.range(0));
  const sim::Engagement engagement(model, sim::Scenario{n, n}, 300.0, 1);
  for (auto _ : state) {
    Assignment a = Allocate(engagement, sim::Team::kRed);
    benchmark::DoNotOptimize(a.target.data());
  }
}
BENCHMARK(BM_Allocate)->Arg(2)->Arg(8)->Arg(16)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace wingman::team
