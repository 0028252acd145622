#include "rl/replay.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <set>
#include <thread>
#include <vector>

namespace wingman::rl {
namespace {

// A transition whose every field encodes `id`, so a torn copy is detectable.
Transition Tagged(std::uint32_t id) {
  Transition t;
  for (int i = 0; i < sim::kObservationSize; ++i) {
    t.obs[i] = static_cast<float>(id) + 0.001f * static_cast<float>(i);
    t.next_obs[i] = -static_cast<float>(id) - 0.001f * static_cast<float>(i);
  }
  t.action = static_cast<std::int32_t>(id % 15);
  t.reward = static_cast<float>(id) * 0.5f;
  t.terminal = id % 2 == 0;
  return t;
}

bool Consistent(const Batch& b, std::size_t k) {
  const float id = b.obs[k * sim::kObservationSize];
  for (int i = 0; i < sim::kObservationSize; ++i) {
    if (b.obs[k * sim::kObservationSize + i] != id + 0.001f * static_cast<float>(i)) return false;
    if (b.next_obs[k * sim::kObservationSize + i] != -id - 0.001f * static_cast<float>(i)) return false;
  }
  const auto n = static_cast<std::uint32_t>(id);
  return b.actions[k] == n % 15 && b.rewards[k] == id * 0.5f && b.terminals[k] == (n % 2 == 0 ? 1.0f : 0.0f);
}

ReplayConfig Config(std::size_t capacity, bool prioritized = true) {
  ReplayConfig c;
  c.capacity = capacity;
  c.prioritized = prioritized;
  return c;
}

TEST(Replay, RingOverwritesTheOldest) {
  ReplayBuffer buffer(Config(4));
  for (std::uint32_t i = 0; i < 6; ++i) buffer.Add(Tagged(i));
  EXPECT_EQ(buffer.size(), 4u);
  EXPECT_EQ(buffer.total_added(), 6u);
  Batch b;
  sim::Rng rng(1);
  std::set<int> seen;
  for (int k = 0; k < 50; ++k) {
    buffer.Sample(4, 0.4, rng, b);
    for (std::size_t j = 0; j < b.size(); ++j) seen.insert(static_cast<int>(b.obs[j * sim::kObservationSize]));
  }
  EXPECT_EQ(seen, (std::set<int>{2, 3, 4, 5}));
}

TEST(Replay, NewTransitionsEnterAtTheMaximumPriority) {
  ReplayBuffer buffer(Config(8));
  buffer.Add(Tagged(0));
  buffer.Add(Tagged(1));
  EXPECT_DOUBLE_EQ(buffer.Priority(0), 1.0);
  Batch b;
  sim::Rng rng(2);
  buffer.Sample(2, 0.4, rng, b);
  std::vector<float> td(b.size(), 0.0f);
  for (std::size_t k = 0; k < b.size(); ++k) td[k] = b.indices[k] == 0 ? 9.0f : 0.5f;
  buffer.UpdatePriorities(b, td);
  const double p9 = std::pow(9.0 + 1e-6, 0.6);
  buffer.Add(Tagged(2));
  EXPECT_NEAR(buffer.Priority(2), std::max(1.0, p9), 1e-12);
}

TEST(Replay, ImportanceWeightsMatchHandComputedValues) {
  // priorities (after ^alpha) 1, 2, 3, 4 over N = 4: P = p / 10,
  // w_i = (N P_i)^-beta / max_j (N P_j)^-beta = (p_i / p_min)^-beta
  ReplayConfig c = Config(4);
  c.alpha = 1.0;
  c.epsilon = 0.0;
  ReplayBuffer buffer(c);
  for (std::uint32_t i = 0; i < 4; ++i) buffer.Add(Tagged(i));
  Batch all;
  all.indices = {0, 1, 2, 3};
  all.generations = {1, 2, 3, 4};
  buffer.UpdatePriorities(all, std::vector<float>{1.0f, 2.0f, 3.0f, 4.0f});
  const double beta = 0.5;
  sim::Rng rng(3);
  Batch b;
  for (int rep = 0; rep < 20; ++rep) {
    buffer.Sample(8, beta, rng, b);
    for (std::size_t k = 0; k < b.size(); ++k) {
      const double p = static_cast<double>(b.indices[k]) + 1.0;
      EXPECT_NEAR(b.weights[k], std::pow(p / 1.0, -beta), 1e-6) << "index " << b.indices[k];
    }
  }
}

TEST(Replay, ShardedWeightsAreNormalisedOverEveryShard) {
  // shard A: priorities 1, 2 (total 3); shard B: 4, 4 (total 8); each gives half
  // the batch, so P_A(i) = p_i / 6 and P_B(i) = p_i / 16 over N = 4 transitions;
  // the largest weight belongs to the smallest P of either shard (A's 1/6):
  // w_i = (N P_i)^-beta / (N P_min)^-beta = (P_i / P_min)^-beta
  ReplayConfig c = Config(2);
  c.alpha = 1.0;
  c.epsilon = 0.0;
  ReplayBuffer a(c), b(c);
  for (std::uint32_t i = 0; i < 2; ++i) {
    a.Add(Tagged(i));
    b.Add(Tagged(i));
  }
  Batch both;
  both.indices = {0, 1};
  both.generations = {1, 2};
  a.UpdatePriorities(both, std::vector<float>{1.0f, 2.0f});
  b.UpdatePriorities(both, std::vector<float>{4.0f, 4.0f});
  EXPECT_DOUBLE_EQ(a.MinProbability(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(b.MinProbability(), 0.5);
  const double beta = 0.4, p_min = std::min(0.5 * a.MinProbability(), 0.5 * b.MinProbability());
  const ShardedReplay view_a{0.5, p_min}, view_b{0.5, p_min};
  sim::Rng rng(4);
  Batch out;
  a.Sample(4, beta, rng, out, &view_a);
  for (std::size_t k = 0; k < out.size(); ++k) {
    const double p = (out.indices[k] == 0 ? 1.0 : 2.0) / 6.0;
    EXPECT_NEAR(out.weights[k], std::pow(p / p_min, -beta), 1e-6);
  }
  b.Sample(4, beta, rng, out, &view_b);
  for (std::size_t k = 0; k < out.size(); ++k) EXPECT_NEAR(out.weights[k], std::pow((4.0 / 16.0) / p_min, -beta), 1e-6);
  // B alone would weigh its equal priorities 1: the other shard's smaller one counts
  b.Sample(4, beta, rng, out);
  for (std::size_t k = 0; k < out.size(); ++k) EXPECT_FLOAT_EQ(out.weights[k], 1.0f);
}

TEST(Replay, StratifiedSamplingCoversThePriorityMass) {
  // one draw per equal segment of the mass: 10 equal priorities, a batch of 10
  // visits every slot exactly once
  ReplayBuffer buffer(Config(10));
  for (std::uint32_t i = 0; i < 10; ++i) buffer.Add(Tagged(i));
  sim::Rng rng(4);
  Batch b;
  buffer.Sample(10, 0.4, rng, b);
  std::set<std::size_t> slots(b.indices.begin(), b.indices.end());
  EXPECT_EQ(slots.size(), 10u);
}

TEST(Replay, ProportionalSamplingFrequencies) {
  ReplayConfig c = Config(3);
  c.alpha = 1.0;
  c.epsilon = 0.0;
  ReplayBuffer buffer(c);
  for (std::uint32_t i = 0; i < 3; ++i) buffer.Add(Tagged(i));
  Batch all;
  all.indices = {0, 1, 2};
  all.generations = {1, 2, 3};
  buffer.UpdatePriorities(all, std::vector<float>{1.0f, 3.0f, 6.0f});
  sim::Rng rng(5);
  Batch b;
  std::vector<int> counts(3, 0);
  for (int rep = 0; rep < 4000; ++rep) {
    buffer.Sample(5, 0.4, rng, b);
    for (std::size_t idx : b.indices) ++counts[idx];
  }
  const double n = 20000.0;
  EXPECT_NEAR(counts[0] / n, 0.1, 0.01);
  EXPECT_NEAR(counts[1] / n, 0.3, 0.015);
  EXPECT_NEAR(counts[2] / n, 0.6, 0.015);
}

TEST(Replay, UniformModeHasUnitWeights) {
  ReplayBuffer buffer(Config(16, false));
  for (std::uint32_t i = 0; i < 16; ++i) buffer.Add(Tagged(i));
  sim::Rng rng(6);
  Batch b;
  buffer.Sample(32, 0.4, rng, b);
  for (float w : b.weights) EXPECT_EQ(w, 1.0f);
  for (std::size_t k = 0; k < b.size(); ++k) EXPECT_TRUE(Consistent(b, k));
}

TEST(Replay, PriorityUpdatesOfOverwrittenSlotsAreDropped) {
  ReplayBuffer buffer(Config(2));
  buffer.Add(Tagged(0));
  buffer.Add(Tagged(1));
  sim::Rng rng(7);
  Batch b;
  buffer.Sample(2, 0.4, rng, b);
  buffer.Add(Tagged(2));  // overwrites slot 0 after the sample
  buffer.UpdatePriorities(b, std::vector<float>(b.size(), 100.0f));
  EXPECT_DOUBLE_EQ(buffer.Priority(0), 1.0);  // the new transition keeps its entry priority
}

TEST(Replay, ConcurrentWritersAndOneLearnerLoseAndTearNothing) {
  constexpr int kWriters = 3;
  constexpr std::uint32_t kPerWriter = 20000;
  ReplayBuffer buffer(Config(100000));
  std::atomic<bool> writing{true};
  std::atomic<int> torn{0};
  std::thread learner([&] {
    sim::Rng rng(8);
    Batch b;
    while (writing.load()) {
      if (buffer.size() == 0) continue;
      buffer.Sample(64, 0.5, rng, b);
      for (std::size_t k = 0; k < b.size(); ++k)
        if (!Consistent(b, k)) ++torn;
      buffer.UpdatePriorities(b, std::vector<float>(b.size(), 0.3f));
    }
  });
  std::vector<std::thread> writers;
  for (int w = 0; w < kWriters; ++w) {
    writers.emplace_back([&buffer, w] {
      std::vector<Transition> chunk;
      for (std::uint32_t i = 0; i < kPerWriter; ++i) {
        chunk.push_back(Tagged(static_cast<std::uint32_t>(w) * kPerWriter + i + 1));
        if (chunk.size() == 8) {
          buffer.Add(chunk);
          chunk.clear();
        }
      }
      buffer.Add(chunk);
    });
  }
  for (std::thread& t : writers) t.join();
  writing = false;
  learner.join();
  EXPECT_EQ(torn.load(), 0);
  EXPECT_EQ(buffer.total_added(), kWriters * kPerWriter);
  ASSERT_EQ(buffer.size(), kWriters * kPerWriter);
  // every transition is there exactly once, intact
  std::set<std::uint32_t> ids;
  for (std::size_t i = 0; i < buffer.size(); ++i) {
    const Transition t = buffer.Get(i);
    const auto id = static_cast<std::uint32_t>(t.obs[0]);
    EXPECT_EQ(t.next_obs[5], -static_cast<float>(id) - 0.005f);
    ids.insert(id);
  }
  EXPECT_EQ(ids.size(), kWriters * kPerWriter);
  EXPECT_EQ(*ids.begin(), 1u);
  EXPECT_EQ(*ids.rbegin(), kWriters * kPerWriter);
}

}  // namespace
}  // namespace wingman::rl
