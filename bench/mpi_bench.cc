// The data-parallel learner's costs as the ranks of an mpirun job: the allreduce
// of the paper network's gradient (1.06 M floats) on this machine's loopback, and
// one update at batch 1024 split over the ranks (its share each, the gradient
// allreduced). Every benchmark runs a fixed number of iterations so that the
// ranks' collectives pair up; rank 0 reports.
// Run: OMP_WAIT_POLICY=PASSIVE mpirun -np 2 build/bench/wingman_mpi_bench
//      (and without mpirun: the one-process baseline); WINGMAN_BENCH_THREADS sets
//      the BLAS threads per rank (default 1).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include <ATen/Parallel.h>
#include <torch/torch.h>

#include "dist/mpi.h"
#include "random_batch.h"
#include "rl/learner.h"
#include "sim/actions.h"
#include "sim/observation.h"
#include "sim/rng.h"

namespace wingman::rl {
namespace {

dist::Communicator* g_world = nullptr;

int Threads() {
  const char* t = std::getenv("WINGMAN_BENCH_THREADS");
  return t != nullptr ? std::max(1, std::atoi(t)) : 1;
}

std::int64_t PaperParameters() {
  const QNetwork net(sim::kObservationSize, config::LearnerConfig{}.hidden, sim::kActionCount);
  std::int64_t n = 0;
  for (const auto& p : net->parameters()) n += p.numel();
  return n;
}

void BM_AllreduceGradient(benchmark::State& state) {
  std::vector<float> gradient(static_cast<std::size_t>(PaperParameters()), 1.0f);
  for (auto _ : state) g_world->AllreduceSum(gradient);
  state.counters["ranks"] = g_world->size();
  state.counters["floats"] = static_cast<double>(gradient.size());
  state.counters["MB"] = 4.0 * gradient.size() / 1e6;
}

void BM_DataParallelUpdatePaper(benchmark::State& state) {
  at::init_num_threads();
  torch::set_num_threads(Threads());
  config::LearnerConfig config;  // the paper network and batch 1024
  config.threads = Threads();
  Learner learner(config);
  learner.set_communicator(*g_world);
  const std::int64_t share = dist::ShareOf(config.batch_size, g_world->rank(), g_world->size());
  const Batch b = RandomBatch(static_cast<std::size_t>(share), 1 + static_cast<std::uint64_t>(g_world->rank()));
  std::vector<float> td;
  for (auto _ : state) benchmark::DoNotOptimize(learner.Update(b, td).loss);
  state.counters["ranks"] = g_world->size();
  state.counters["threads_per_rank"] = Threads();
  state.counters["batch_per_rank"] = static_cast<double>(share);
  state.counters["updates_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_AllreduceGradient)
    ->Iterations(100)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DataParallelUpdatePaper)
    ->Iterations(20)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

class Silent : public benchmark::BenchmarkReporter {
 public:
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>&) override {}
};

}  // namespace
}  // namespace wingman::rl

int main(int argc, char** argv) {
  wingman::rl::g_world = &wingman::dist::JoinJob(&argc, &argv);
  benchmark::Initialize(&argc, argv);
  wingman::rl::Silent silent;
  if (wingman::rl::g_world->root())
    benchmark::RunSpecifiedBenchmarks();
  else
    benchmark::RunSpecifiedBenchmarks(&silent);
  benchmark::Shutdown();
  return 0;
}
