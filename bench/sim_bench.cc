// Simulator speed: decision steps per second and matrix-game decisions.
// Run: build/bench/wingman_bench (figures quoted in the README come from here).
#include <benchmark/benchmark.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "sim/engagement.h"
#include "sim/evasion.h"
#include "sim/matrix_game.h"
#include "sim/policy.h"
#include "sim/rollout_kernels.h"
#include "sim/scripted.h"
#include "sim/shield.h"

namespace wingman::sim {
namespace {

// The process's rollout kernel for one benchmark (sim/rollout_kernels.h): the
// ...Scalar twins time the scalar reference beside the SIMD kernel in one run.
class RolloutKernelScope {
 public:
  explicit RolloutKernelScope(SimdKernel kernel) : before_(ActiveRolloutKernel()) { SetActiveRolloutKernel(kernel); }
  ~RolloutKernelScope() { SetActiveRolloutKernel(before_); }
  RolloutKernelScope(const RolloutKernelScope&) = delete;
  RolloutKernelScope& operator=(const RolloutKernelScope&) = delete;

 private:
  SimdKernel before_;
};

constexpr SimdKernel kDefaultKernel = SimdKernel::kBest;

// Steps engagements of `scenario` back to back (a new seed when one ends),
// counting decision steps: policies' decisions plus one Engagement::Step.
void StepLoop(benchmark::State& state, const char* scenario_name, Policy& red, Policy& blue) {
  const Model model;
  const Scenario scenario = ParseScenario(scenario_name);
  std::uint64_t seed = 1;
  auto engagement = std::make_unique<Engagement>(model, scenario, 300.0, seed);
  red.Reset(*engagement, Team::kRed, seed);
  blue.Reset(*engagement, Team::kBlue, seed + 1);
  std::vector<Controls> controls(engagement->uav_count());
  std::int64_t steps = 0;
  for (auto _ : state) {
    if (engagement->done()) {
      state.PauseTiming();
      engagement = std::make_unique<Engagement>(model, scenario, 300.0, ++seed);
      red.Reset(*engagement, Team::kRed, seed);
      blue.Reset(*engagement, Team::kBlue, seed + 1);
      state.ResumeTiming();
    }
    red.Decide(*engagement, Team::kRed, controls);
    blue.Decide(*engagement, Team::kBlue, controls);
    engagement->Step(controls);
    ++steps;
  }
  state.SetItemsProcessed(steps);
  state.counters["decision_steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

// 1v1, a red flying random manoeuvres (standing in for a learner's actions)
// against a scripted circling target: the basic-training environment step.
void BM_StepDuelScripted(benchmark::State& state) {
  RandomPolicy red;
  CirclePolicy blue;
  StepLoop(state, "1v1", red, blue);
}
BENCHMARK(BM_StepDuelScripted);

// The simulator alone: 1v1 straight vs straight (no decision cost).
void BM_StepDuelStraight(benchmark::State& state) {
  StraightPolicy red, blue;
  StepLoop(state, "1v1", red, blue);
}
BENCHMARK(BM_StepDuelStraight);

// 3v2 with the matrix game flying both teams.
void BM_Step3v2MatrixBothSides(benchmark::State& state) {
  MatrixGamePolicy red, blue;
  StepLoop(state, "3v2", red, blue);
}
BENCHMARK(BM_Step3v2MatrixBothSides);

// One matrix-game decision of one blue UAV against 1, 2 or 3 live red UAVs
// (its 15 rollouts, 15 per red, and the payoff matrices).
template <SimdKernel kKernel>
void BM_MatrixGameDecision(benchmark::State& state) {
  const RolloutKernelScope kernel(kKernel);
  const Model model;
  const int reds = static_cast<int>(state.range(0));
  Engagement engagement(model, Scenario{reds, 1}, 300.0, 42);
  MatrixGamePolicy policy;
  const int blue = reds;  // blues follow the reds
  for (auto _ : state) benchmark::DoNotOptimize(policy.ChooseAction(engagement, blue));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MatrixGameDecision<kDefaultKernel>)
    ->Name("BM_MatrixGameDecision")
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MatrixGameDecision<SimdKernel::kScalar>)
    ->Name("BM_MatrixGameDecisionScalar")
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Unit(benchmark::kMicrosecond);

// One UAV's 15 one-period rollouts (ActionRollouts::Compute) by kernel: 0 the scalar
// reference, 1 AVX2, 2 AVX-512 (skipped where the CPU lacks it).
void BM_ActionRollouts(benchmark::State& state) {
  const SimdKernel kernel = std::array{SimdKernel::kScalar, SimdKernel::kAvx2, SimdKernel::kAvx512}[state.range(0)];
  if (!SimdKernelSupported(kernel)) {
    state.SkipWithError("this CPU does not run the kernel");
    return;
  }
  const Model model;
  UavState start;
  start.z_m = 7000.0;
  start.v_mps = 200.0;
  ActionRollouts rollouts;
  for (auto _ : state) {
    rollouts.Compute(start, model, kernel);
    benchmark::DoNotOptimize(rollouts.End(0));
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::string(SimdKernelName(kernel)));
}
BENCHMARK(BM_ActionRollouts)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

// A close 1v1 (the blue 1 km off red0's wing, inside the 3.2 km pruning
// distance, so the shield's depth-2 look-ahead runs).
Engagement CloseDuel(const Model& model) {
  UavState red, blue;
  red.z_m = blue.z_m = 7000.0;
  red.v_mps = blue.v_mps = 200.0;
  blue.x_m = 1000.0;
  blue.y_m = -300.0;
  blue.psi_rad = -1.2;
  return Engagement(model, Scenario{1, 1}, 300.0, std::vector<UavState>{red, blue});
}

// One safety-shield decision of red0 in the close 1v1 at depth 1 or 2: Prepare
// plus Decide, for a preference that ranks the actions by index (the search
// stops at the first safe one).
template <SimdKernel kKernel>
void BM_ShieldDecision(benchmark::State& state) {
  const RolloutKernelScope kernel(kKernel);
  Model model;
  model.shield.depth = static_cast<int>(state.range(0));
  const Engagement engagement = CloseDuel(model);
  std::vector<float> preference(kActionCount);
  for (int i = 0; i < kActionCount; ++i) preference[i] = static_cast<float>(kActionCount - i);
  SafetyShield shield;
  for (auto _ : state) {
    shield.Prepare(engagement);
    benchmark::DoNotOptimize(shield.Decide(engagement, 0, preference));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ShieldDecision<kDefaultKernel>)->Name("BM_ShieldDecision")->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ShieldDecision<SimdKernel::kScalar>)
    ->Name("BM_ShieldDecisionScalar")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMicrosecond);

// Every action's threat counts in the same state (the full search, which a
// decision needs only when no action is safe).
void BM_ShieldThreatCounts(benchmark::State& state) {
  Model model;
  model.shield.depth = static_cast<int>(state.range(0));
  const Engagement engagement = CloseDuel(model);
  SafetyShield shield;
  for (auto _ : state) {
    shield.Prepare(engagement);
    benchmark::DoNotOptimize(shield.Threats(engagement, 0));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ShieldThreatCounts)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
// The decisions of a whole 2v2 episode (both sides flown by the matrix game, 300 s):
// red0's shield decision at every state it flew through, for the matrix game's
// own ranking as the preference, at depth 1 or 2 (the first argument). Per
// decision, averaged over far, close and unsafe states as an episode meets them;
// the second argument 1 times the full threat counts instead of the decision.
void BM_ShieldDecisionEpisode(benchmark::State& state) {
  Model model;
  model.shield.depth = static_cast<int>(state.range(0));
  Engagement engagement(model, ParseScenario("2v2"), 300.0, 7);
  MatrixGamePolicy red, blue;
  red.Reset(engagement, Team::kRed, 7);
  blue.Reset(engagement, Team::kBlue, 8);
  std::vector<Engagement> states;
  std::vector<std::vector<float>> preferences;
  std::vector<Controls> controls(engagement.uav_count());
  const MatrixGame game(model);
  std::vector<ActionRollouts> rollouts(engagement.uav_count());
  std::vector<const ActionRollouts*> opponents;
  while (!engagement.done() && engagement.uav(0).alive) {
    for (int id = 0; id < engagement.uav_count(); ++id)
      if (engagement.uav(id).alive) rollouts[id].Compute(engagement.uav(id).state, model);
    LiveOpponentRollouts(engagement, 0, rollouts, opponents);
    const Scores scores = game.Score(rollouts[0], opponents);
    states.push_back(engagement);
    preferences.emplace_back(scores.begin(), scores.end());
    red.Decide(engagement, Team::kRed, controls);
    blue.Decide(engagement, Team::kBlue, controls);
    engagement.Step(controls);
  }
  SafetyShield shield;
  std::size_t k = 0;
  for (auto _ : state) {
    shield.Prepare(states[k]);
    if (state.range(1) == 0) {
      benchmark::DoNotOptimize(shield.Decide(states[k], 0, preferences[k]));
    } else {
      benchmark::DoNotOptimize(shield.Threats(states[k], 0));
    }
    k = (k + 1) % states.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["decisions"] = static_cast<double>(states.size());
}
BENCHMARK(BM_ShieldDecisionEpisode)->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kMicrosecond);

// The drag manoeuvre's scores (team-extend's free fighter) for one red in a close
// 2v1: it computes its own rollouts, beside the shield's (BM_ShieldDecision).
Engagement CloseTwoVersusOne(const Model& model) {
  UavState lead, red, blue;
  lead.z_m = red.z_m = blue.z_m = 7000.0;
  lead.v_mps = red.v_mps = blue.v_mps = 200.0;
  lead.y_m = -2000.0;
  red.x_m = 1000.0;
  red.y_m = -300.0;
  return Engagement(model, Scenario{2, 1}, 300.0, std::vector<UavState>{lead, red, blue});
}

void BM_DragScores(benchmark::State& state) {
  const Model model;
  const Engagement engagement = CloseTwoVersusOne(model);
  Evasion evasion;
  for (auto _ : state) benchmark::DoNotOptimize(evasion.Score(engagement, 1));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DragScores)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace wingman::sim
