// Learner and actor speed: the paper network's update beside the machine's
// sgemm throughput measured in the same run, batched actor decisions, replay,
// the multi-UAV training environment's step.
// Run: build/bench/wingman_rl_bench (set OMP_WAIT_POLICY=PASSIVE as train does).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <ATen/Parallel.h>
#include <torch/torch.h>

#include "random_batch.h"
#include "rl/adam_step.h"
#include "rl/dense_mlp.h"
#include "rl/learner.h"
#include "rl/model_io.h"
#include "rl/replay.h"
#include "rl/team_env.h"
#include "sim/actions.h"
#include "sim/observation.h"

namespace wingman::rl {
namespace {

config::LearnerConfig Paper(int threads, config::Gemm gemm, config::Precision precision) {
  config::LearnerConfig c;  // the defaults are the paper preset's network and batch
  c.threads = threads;
  c.gemm = gemm;
  c.precision = precision;
  return c;
}

// The paper learner at `threads` threads after one update on `batch`: the
// steady state, where the pass's buffers and Adam's state exist.
std::unique_ptr<Learner> WarmPaperLearner(int threads, const Batch& batch, config::Gemm gemm = config::Gemm::kOneDnn,
                                          config::Precision precision = config::Precision::kFp32) {
  at::init_num_threads();
  torch::set_num_threads(threads);
  auto learner = std::make_unique<Learner>(Paper(threads, gemm, precision));
  std::vector<float> td;
  learner->Update(batch, td);
  return learner;
}

// FLOPs of one Double DQN update: forward passes on s (online), s' (online and
// target), and a backward pass costing about two forwards.
double UpdateFlops(const QNetwork& net, std::int64_t batch) {
  return 5.0 * 2.0 * static_cast<double>(net->MacsPerSample()) * static_cast<double>(batch);
}

void BM_LearnerUpdatePaper(benchmark::State& state) {
  const Batch batch = RandomBatch(1024);
  const auto learner = WarmPaperLearner(static_cast<int>(state.range(0)), batch);
  std::vector<float> td;
  for (auto _ : state) benchmark::DoNotOptimize(learner->Update(batch, td).loss);
  const double flops = UpdateFlops(learner->online(), 1024);
  state.counters["GFLOP_per_update"] = flops / 1e9;
  state.counters["GFLOPs"] = benchmark::Counter(flops * state.iterations() / 1e9, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LearnerUpdatePaper)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Runs `first` then `second` once per iteration, so that both see the same
// moments of a noisy machine; the iteration's manual time is `first`'s. Returns
// the two's total seconds.
template <class First, class Second>
std::pair<double, double> Alternate(benchmark::State& state, First first, Second second) {
  using Clock = std::chrono::steady_clock;
  double first_s = 0, second_s = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    first();
    const auto t1 = Clock::now();
    second();
    const auto t2 = Clock::now();
    first_s += std::chrono::duration<double>(t1 - t0).count();
    second_s += std::chrono::duration<double>(t2 - t1).count();
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
  }
  return {first_s, second_s};
}

// An alternating benchmark's runs: 1 and 2 threads, 3 x 30 iterations of both halves.
void AlternatingAtOneAndTwoThreads(benchmark::internal::Benchmark* b) {
  b->Arg(1)->Arg(2)->Iterations(30)->Repetitions(3)->Unit(benchmark::kMillisecond)->UseManualTime();
}

// The paper update under two learner settings, in alternation (one of each per
// iteration, the same batch), so that both see the same moments of a noisy
// machine: counters `<first>_ms`, `<second>_ms` and `<first>_speedup` (second's
// time ÷ first's).
void AlternateUpdates(benchmark::State& state, const std::string& first, config::Gemm first_gemm,
                      config::Precision first_precision, const std::string& second, config::Gemm second_gemm,
                      config::Precision second_precision) {
  const int threads = static_cast<int>(state.range(0));
  const Batch batch = RandomBatch(1024);
  const auto a = WarmPaperLearner(threads, batch, first_gemm, first_precision);
  const auto b = WarmPaperLearner(threads, batch, second_gemm, second_precision);
  std::vector<float> td;
  const auto [a_s, b_s] = Alternate(
      state, [&] { benchmark::DoNotOptimize(a->Update(batch, td).loss); },
      [&] { benchmark::DoNotOptimize(b->Update(batch, td).loss); });
  const double n = static_cast<double>(state.iterations());
  state.counters[first + "_ms"] = 1e3 * a_s / n;
  state.counters[second + "_ms"] = 1e3 * b_s / n;
  state.counters[first + "_speedup"] = b_s / a_s;
}

// learner.gemm: the same update on oneDNN's matmul and on LibTorch's BLAS.
// onednn_speedup = BLAS time ÷ oneDNN time.
void BM_LearnerUpdateOneDnnOverBlas(benchmark::State& state) {
  AlternateUpdates(state, "onednn", config::Gemm::kOneDnn, config::Precision::kFp32, "blas", config::Gemm::kBlas,
                   config::Precision::kFp32);
}
BENCHMARK(BM_LearnerUpdateOneDnnOverBlas)->Apply(AlternatingAtOneAndTwoThreads);

// learner.precision: the same update with bf16 and with fp32 GEMM operands, both
// on oneDNN. bf16_speedup = fp32 time ÷ bf16 time.
void BM_LearnerUpdateBf16OverFp32(benchmark::State& state) {
  AlternateUpdates(state, "bf16", config::Gemm::kOneDnn, config::Precision::kBf16, "fp32", config::Gemm::kOneDnn,
                   config::Precision::kFp32);
}
BENCHMARK(BM_LearnerUpdateBf16OverFp32)->Apply(AlternatingAtOneAndTwoThreads);

// The BLAS update's share of sgemm's throughput (learner.gemm = blas), measured in alternation: each
// iteration runs one update and then as many sgemms (the largest layer's shape)
// as make the same FLOPs, so both see the same moments of a noisy machine.
// of_sgemm = update GFLOP/s ÷ sgemm GFLOP/s.
void BM_LearnerUpdateOfSgemm(benchmark::State& state) {
  const Batch batch = RandomBatch(1024);
  const auto learner = WarmPaperLearner(static_cast<int>(state.range(0)), batch, config::Gemm::kBlas);
  std::vector<float> td;
  torch::manual_seed(0);
  const torch::Tensor a = torch::randn({1024, 512}), b = torch::randn({512, 1024});
  torch::Tensor c = torch::empty({1024, 1024});
  const double update_flops = UpdateFlops(learner->online(), 1024), gemm_flops = 2.0 * 1024 * 512 * 1024;
  const int gemms = static_cast<int>(std::lround(update_flops / gemm_flops));
  const auto [update_s, gemm_s] = Alternate(
      state, [&] { benchmark::DoNotOptimize(learner->Update(batch, td).loss); },
      [&] {
        for (int k = 0; k < gemms; ++k) torch::mm_out(c, a, b);
        benchmark::DoNotOptimize(c.data_ptr<float>());
      });
  const double n = static_cast<double>(state.iterations());
  const double update_rate = update_flops * n / update_s, gemm_rate = gemms * gemm_flops * n / gemm_s;
  state.counters["update_GFLOPs"] = update_rate / 1e9;
  state.counters["sgemm_GFLOPs"] = gemm_rate / 1e9;
  state.counters["of_sgemm"] = update_rate / gemm_rate;
}
BENCHMARK(BM_LearnerUpdateOfSgemm)->Apply(AlternatingAtOneAndTwoThreads);

// The machine's sgemm at the network's largest layer shape (1024 x 512 by 512 x 1024).
// The update at the batch a rank takes when batch 1024 is split over N ranks
// (1024 / N): what data-parallel scaling can gain per rank (README's estimate).
void BM_LearnerUpdatePaperShare(benchmark::State& state) {
  const auto batch = static_cast<std::size_t>(state.range(0));
  const Batch b = RandomBatch(batch);
  const auto learner = WarmPaperLearner(static_cast<int>(state.range(1)), b);
  std::vector<float> td;
  for (auto _ : state) benchmark::DoNotOptimize(learner->Update(b, td).loss);
  state.counters["batch"] = static_cast<double>(batch);
}
BENCHMARK(BM_LearnerUpdatePaperShare)
    ->ArgsProduct({{8, 32, 128, 512, 1024}, {2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Adam's step over the paper network's 1.06 M parameters: LibTorch's (arg 0)
// against rl::FusedAdamStep (arg 1), at 1 and 2 threads, in one run.
void BM_AdamStepPaper(benchmark::State& state) {
  const bool fused = state.range(0) == 1;
  at::init_num_threads();
  torch::set_num_threads(static_cast<int>(state.range(1)));
  torch::manual_seed(1);
  QNetwork net(sim::kObservationSize, std::vector<std::int64_t>{512, 1024, 512}, sim::kActionCount);
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(1e-4));
  for (auto& p : net->parameters()) p.mutable_grad() = torch::randn_like(p) * 1e-3;
  for (auto _ : state) {
    if (fused)
      FusedAdamStep(adam);
    else
      adam.step();
  }
  state.SetLabel(fused ? "FusedAdamStep" : "torch::optim::Adam");
}
BENCHMARK(BM_AdamStepPaper)->ArgsProduct({{0, 1}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Sgemm(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  at::init_num_threads();
  torch::set_num_threads(threads);
  torch::manual_seed(0);
  const torch::Tensor a = torch::randn({1024, 512}), b = torch::randn({512, 1024});
  for (auto _ : state) benchmark::DoNotOptimize(torch::mm(a, b));
  const double flops = 2.0 * 1024 * 512 * 1024;
  state.counters["GFLOPs"] = benchmark::Counter(flops * state.iterations() / 1e9, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sgemm)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// One batched greedy decision of the actor for N environments (paper network, one
// thread, rl::DenseMlp as rl::Actor flies it, then the argmax per row).
void BM_ActorDecision(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  torch::manual_seed(1);
  QNetwork net(sim::kObservationSize, config::ParseHidden("512,1024,512"), sim::kActionCount);
  const DenseMlp dense(WeightsOf(net, "pursuit"));
  std::vector<float> obs(n * sim::kObservationSize, 0.1f), q(n * sim::kActionCount);
  std::vector<int> actions(n);
  for (auto _ : state) {
    dense.Forward(obs, n, q);
    for (std::size_t k = 0; k < n; ++k) {
      const float* row = q.data() + k * sim::kActionCount;
      actions[k] = static_cast<int>(std::max_element(row, row + sim::kActionCount) - row);
    }
    benchmark::DoNotOptimize(actions.data());
  }
  state.counters["decisions_per_s"] =
      benchmark::Counter(static_cast<double>(n * state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ActorDecision)->Arg(1)->Arg(4)->Arg(8)->Unit(benchmark::kMicrosecond);

// The policies' forward pass: the paper network on N observations (one thread),
// LibTorch's (arg 0) against rl::DenseMlp's portable (1), AVX2 (2) and AVX-512
// (3) kernels, in one run.
void BM_PolicyForward(benchmark::State& state) {
  at::init_num_threads();
  torch::set_num_threads(1);
  torch::NoGradGuard no_grad;
  const auto n = state.range(1);
  constexpr std::array kKernels = {MlpKernel::kBest, MlpKernel::kPortable, MlpKernel::kAvx2, MlpKernel::kAvx512};
  const bool dense = state.range(0) > 0;
  const MlpKernel kernel = kKernels[static_cast<std::size_t>(state.range(0))];
  if (dense && !KernelSupported(kernel)) {
    state.SkipWithError("this CPU does not run the kernel");
    return;
  }
  torch::manual_seed(1);
  QNetwork net(sim::kObservationSize, std::vector<std::int64_t>{512, 1024, 512}, sim::kActionCount);
  DenseMlp mlp(WeightsOf(net, "pursuit"), dense ? kernel : MlpKernel::kBest);
  std::vector<float> obs(static_cast<std::size_t>(n) * sim::kObservationSize, 0.1f);
  std::vector<float> q(static_cast<std::size_t>(n) * sim::kActionCount);
  for (auto _ : state) {
    if (dense) {
      mlp.Forward(obs, static_cast<std::size_t>(n), q);
      benchmark::DoNotOptimize(q.data());
    } else {
      benchmark::DoNotOptimize(
          net->forward(torch::from_blob(obs.data(), {n, sim::kObservationSize})).contiguous().data_ptr<float>());
    }
  }
  state.counters["MFLOP_per_s"] = benchmark::Counter(
      2.0 * static_cast<double>(net->MacsPerSample() * n) * 1e-6 * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
  state.SetLabel(dense ? std::string("DenseMlp ") + std::string(KernelName(kernel)) : std::string("LibTorch"));
}
BENCHMARK(BM_PolicyForward)->ArgsProduct({{0, 1, 2, 3}, {1, 3}})->Unit(benchmark::kMicrosecond);

// The floor under a batch-1 forward pass: reading the paper network's 4.25 MB of
// float32 weights once, with the same cache state as BM_PolicyForward's repeated
// passes, in the widest loads this CPU has (arg 1: AVX-512, 64 bytes; arg 0: AVX2,
// 32 bytes), four independent XOR chains so that only the reading limits it.
#if defined(__x86_64__)
__attribute__((target("avx2"))) std::uint32_t XorAvx2(const std::uint32_t* p, std::size_t n) {
  __m256i a = _mm256_setzero_si256(), b = a, c = a, d = a;
  for (std::size_t i = 0; i + 32 <= n; i += 32) {
    a = _mm256_xor_si256(a, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + i)));
    b = _mm256_xor_si256(b, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + i + 8)));
    c = _mm256_xor_si256(c, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + i + 16)));
    d = _mm256_xor_si256(d, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + i + 24)));
  }
  const __m256i x = _mm256_xor_si256(_mm256_xor_si256(a, b), _mm256_xor_si256(c, d));
  return static_cast<std::uint32_t>(_mm256_extract_epi32(x, 0) ^ _mm256_extract_epi32(x, 7));
}
__attribute__((target("avx512f"))) std::uint32_t XorAvx512(const std::uint32_t* p, std::size_t n) {
  __m512i a = _mm512_setzero_si512(), b = a, c = a, d = a;
  for (std::size_t i = 0; i + 64 <= n; i += 64) {
    a = _mm512_xor_si512(a, _mm512_loadu_si512(p + i));
    b = _mm512_xor_si512(b, _mm512_loadu_si512(p + i + 16));
    c = _mm512_xor_si512(c, _mm512_loadu_si512(p + i + 32));
    d = _mm512_xor_si512(d, _mm512_loadu_si512(p + i + 48));
  }
  alignas(64) std::uint32_t lanes[16];
  _mm512_store_si512(lanes, _mm512_xor_si512(_mm512_xor_si512(a, b), _mm512_xor_si512(c, d)));
  return lanes[0] ^ lanes[15];
}
#endif
void BM_StreamPaperWeights(benchmark::State& state) {
#if defined(__x86_64__)
  const bool wide = state.range(0) == 1;
  if (!KernelSupported(wide ? MlpKernel::kAvx512 : MlpKernel::kAvx2)) {
    state.SkipWithError("this CPU has no such loads");
    return;
  }
  QNetwork net(sim::kObservationSize, std::vector<std::int64_t>{512, 1024, 512}, sim::kActionCount);
  const std::size_t n = static_cast<std::size_t>(torch::nn::utils::parameters_to_vector(net->parameters()).numel());
  AlignedFloats storage(n);  // the weights' bits, aligned as DenseMlp's panels are
  const auto* bits = reinterpret_cast<const std::uint32_t*>(storage.data());
  for (auto _ : state) benchmark::DoNotOptimize(wide ? XorAvx512(bits, n) : XorAvx2(bits, n));
  const double bytes = static_cast<double>(n * sizeof(float));
  state.counters["MB"] = bytes / 1e6;
  state.counters["GB_per_s"] =
      benchmark::Counter(bytes * static_cast<double>(state.iterations()) / 1e9, benchmark::Counter::kIsRate);
  state.SetLabel(wide ? "AVX-512 loads" : "AVX2 loads");
#else
  state.SkipWithError("x86 only");
#endif
}
BENCHMARK(BM_StreamPaperWeights)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_ReplayInsert(benchmark::State& state) {
  ReplayBuffer buffer(ReplayConfig{});
  std::vector<Transition> chunk(8);
  for (auto _ : state) buffer.Add(chunk);
  state.SetItemsProcessed(8 * state.iterations());
}
BENCHMARK(BM_ReplayInsert);

// One decision period of the multi-UAV training environment (pursuit learners,
// the matrix-game blue team deciding, allocation, observations), straight-ahead
// red actions; arg: 0 = 2v1, 1 = 2v2, 2 = 3v2.
void BM_TeamEnvStep(benchmark::State& state) {
  const sim::Scenario scenario =
      std::array{sim::Scenario{2, 1}, sim::Scenario{2, 2}, sim::Scenario{3, 2}}[state.range(0)];
  const sim::Model model;
  TeamEnv env(model, Role::kPursuit, {scenario}, 300.0, 1);
  const int straight = sim::ActionIndex(sim::Direction::kStraight, sim::Throttle::kHold);
  std::vector<Transition> transitions;
  std::vector<int> learner_actions, partner_actions;
  for (auto _ : state) {
    learner_actions.assign(env.learners().size(), straight);
    partner_actions.assign(env.partners().size(), straight);
    transitions.clear();
    benchmark::DoNotOptimize(env.Step(learner_actions, partner_actions, {}, transitions));
  }
  state.SetLabel(scenario.Name());
}
BENCHMARK(BM_TeamEnvStep)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_ReplaySample(benchmark::State& state) {
  ReplayConfig c;
  c.prioritized = state.range(0) != 0;
  ReplayBuffer buffer(c);
  std::vector<Transition> chunk(1000);
  for (int k = 0; k < 100; ++k) buffer.Add(chunk);
  sim::Rng rng(2);
  Batch b;
  for (auto _ : state) {
    buffer.Sample(1024, 0.4, rng, b);
    buffer.UpdatePriorities(b, std::vector<float>(1024, 0.5f));
  }
  state.SetItemsProcessed(1024 * state.iterations());
}
BENCHMARK(BM_ReplaySample)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace wingman::rl
