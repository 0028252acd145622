// Data-parallel learners on the ranks of an mpirun job: the allreduced gradient
// is the one-process gradient of the concatenated batch, and the ranks' weights
// stay identical (and equal the one-process learner's) through many updates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "rl/data_parallel.h"
#include "rl/learner.h"
#include "rl/model_io.h"
#include "sim/actions.h"
#include "sim/observation.h"
#include "sim/rng.h"
#include "tests/dist/mpi_world.h"

namespace wingman::rl {
namespace {

using dist::World;

config::LearnerConfig Config() {
  config::LearnerConfig c;
  c.algorithm = config::Algorithm::kDoubleDqn;
  c.hidden = {32, 32};
  c.batch_size = 50;  // uneven shares over 3 ranks: 17, 17, 16
  c.learning_rate = 1e-3;
  c.seed = 5;
  return c;
}

// A batch of `n` random transitions with random importance weights.
Batch RandomBatch(std::size_t n, std::uint64_t seed) {
  sim::Rng rng(seed);
  Batch b;
  for (std::size_t i = 0; i < n; ++i) {
    b.indices.push_back(i);
    b.generations.push_back(0);
    for (int k = 0; k < sim::kObservationSize; ++k) {
      b.obs.push_back(static_cast<float>(2 * rng.Uniform01() - 1));
      b.next_obs.push_back(static_cast<float>(2 * rng.Uniform01() - 1));
    }
    b.actions.push_back(static_cast<std::int64_t>(rng.UniformInt(sim::kActionCount)));
    b.rewards.push_back(static_cast<float>(4 * rng.Uniform01() - 2));
    b.terminals.push_back(rng.Uniform01() < 0.2 ? 1.0f : 0.0f);
    b.weights.push_back(static_cast<float>(0.1 + 0.9 * rng.Uniform01()));
  }
  return b;
}

// Rows [first, first + n) of `b`.
Batch Rows(const Batch& b, std::size_t first, std::size_t n) {
  constexpr std::size_t k = sim::kObservationSize;
  Batch s;
  s.indices.assign(b.indices.begin() + first, b.indices.begin() + first + n);
  s.generations.assign(b.generations.begin() + first, b.generations.begin() + first + n);
  s.obs.assign(b.obs.begin() + first * k, b.obs.begin() + (first + n) * k);
  s.next_obs.assign(b.next_obs.begin() + first * k, b.next_obs.begin() + (first + n) * k);
  s.actions.assign(b.actions.begin() + first, b.actions.begin() + first + n);
  s.rewards.assign(b.rewards.begin() + first, b.rewards.begin() + first + n);
  s.terminals.assign(b.terminals.begin() + first, b.terminals.begin() + first + n);
  s.weights.assign(b.weights.begin() + first, b.weights.begin() + first + n);
  return s;
}

// This rank's share of `whole`, rank by rank as dist::ShareOf splits it.
Batch Share(const Batch& whole) {
  std::size_t first = 0;
  for (int r = 0; r < World().rank(); ++r)
    first += static_cast<std::size_t>(dist::ShareOf(whole.size(), r, World().size()));
  return Rows(whole, first, static_cast<std::size_t>(dist::ShareOf(whole.size(), World().rank(), World().size())));
}

std::vector<float> Flat(const QNetwork& net) {
  std::vector<float> flat;
  for (const auto& p : net->parameters()) {
    const torch::Tensor t = p.detach().contiguous();
    flat.insert(flat.end(), t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
  }
  return flat;
}

TEST(DataParallelLearner, AllreducedGradientIsTheGradientOfTheWholeBatch) {
  torch::set_num_threads(1);
  const Batch whole = RandomBatch(Config().batch_size, 11);
  Learner one(Config());  // one process, the whole batch
  const std::vector<float> expected = one.Gradient(whole);
  Learner parallel(Config());
  parallel.set_communicator(World());
  const std::vector<float> got = parallel.Gradient(Share(whole));
  ASSERT_EQ(got.size(), expected.size());
  double worst = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    worst = std::max(worst, std::abs(static_cast<double>(got[i]) - expected[i]) / (1e-3 + std::abs(expected[i])));
    norm += static_cast<double>(expected[i]) * expected[i];
  }
  EXPECT_GT(norm, 1e-6);  // a gradient that is not nothing
  EXPECT_LT(worst, 1e-4) << "the largest relative difference from the one-process gradient";
  // a rank's own share alone gives another gradient: the allreduce made the difference
  Learner alone(Config());
  const std::vector<float> own = alone.Gradient(Share(whole));
  double apart = 0.0;
  for (std::size_t i = 0; i < own.size(); ++i)
    apart = std::max(apart, std::abs(static_cast<double>(own[i]) - expected[i]));
  EXPECT_GT(apart, 1e-4);
}

TEST(DataParallelLearner, RanksStayIdenticalAndEqualTheOneProcessLearner) {
  torch::set_num_threads(1);
  constexpr int kUpdates = 30;
  Learner parallel(Config());
  parallel.set_communicator(World());
  Learner one(Config());
  std::vector<float> td;
  for (int k = 0; k < kUpdates; ++k) {
    const Batch whole = RandomBatch(Config().batch_size, 1000 + k);
    const double loss = parallel.Update(Share(whole), td).loss;
    const double expected = one.Update(whole, td).loss;
    ASSERT_NEAR(loss, expected, 1e-5 * (1 + std::abs(expected))) << "the whole batch's loss, update " << k;
    if (k % 10 == 9) parallel.SyncTarget(), one.SyncTarget();
  }
  EXPECT_NO_THROW(CheckInStep(World(), WeightsChecksum(parallel.online()), kUpdates));
  const std::vector<float> p = Flat(parallel.online()), o = Flat(one.online());
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) worst = std::max(worst, std::abs(static_cast<double>(p[i]) - o[i]));
  EXPECT_LT(worst, 1e-4) << "after " << kUpdates << " Adam steps at learning rate 1e-3";
  EXPECT_NE(WeightsChecksum(parallel.online()), WeightsChecksum(Learner(Config()).online()));  // it learned
}

TEST(DataParallelLearner, CheckInStepNamesARankThatLeftStep) {
  const std::uint64_t checksum = World().rank() == 1 ? 2 : 1;
  try {
    CheckInStep(World(), checksum, 7);
    FAIL() << "expected the ranks' different checksums to throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("after 7 updates rank 1's weights differ"), std::string::npos) << e.what();
  }
}

TEST(DataParallelReplay, EpisodesOfEveryRankReachRankZeroInStepOrder) {
  std::vector<EpisodeRecord> pending;
  for (int k = 0; k < World().rank() + 1; ++k)
    pending.push_back({100 * (k + 1) + World().rank(), World().rank(), 0.5 * k, sim::Outcome::kWin, 0.1});
  ReplayBuffer replay(ReplayConfig{});
  const UpdateRound round = AgreeOnUpdate(World(), World().rank() == 1, replay, 0.5, pending);
  EXPECT_TRUE(round.stop);  // rank 1 was interrupted: every rank stops
  EXPECT_TRUE(pending.empty());
  if (!World().root()) {
    EXPECT_TRUE(round.episodes.empty());
    return;
  }
  const int n = World().size();
  ASSERT_EQ(round.episodes.size(), static_cast<std::size_t>(n * (n + 1) / 2));
  for (std::size_t i = 1; i < round.episodes.size(); ++i) EXPECT_LE(round.episodes[i - 1].step, round.episodes[i].step);
}

}  // namespace
}  // namespace wingman::rl
