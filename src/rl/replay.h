// Experience replay, uniform or prioritized (Schaul et al. 2016, proportional),
// shared by many writers (the actors) and one reader (the learner).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <span>
#include <vector>

#include "rl/sum_tree.h"
#include "sim/observation.h"
#include "sim/rng.h"

namespace wingman::rl {

/// An observation as the replay keeps it: the first ReplayConfig::observation_size
/// numbers are the observation's (13 for the paper preset), the rest zero.
using ObservationRow = std::array<float, sim::kMaxObservationSize>;
/// The paper's 13 numbers as a row.
inline ObservationRow ToRow(const sim::Observation& o) {
  ObservationRow row{};
  std::copy(o.begin(), o.end(), row.begin());
  return row;
}

struct Transition {
  ObservationRow obs{};
  std::int32_t action = 0;
  float reward = 0.0f;
  ObservationRow next_obs{};
  bool terminal = false;  // no bootstrap from next_obs
  /// Behind a teaching shield: the proposal the shield refused (or, watching a
  /// red that flies alone, would have refused) at obs, and the action it chose
  /// instead, which the large-margin loss ranks above it (learner.margin_loss_weight);
  /// with learner.loss = imitation, `preferred` is the shield's choice for the
  /// network's own ranking at every decision it decided or watched. -1: none.
  std::int32_t refused = -1;
  std::int32_t preferred = -1;
};

struct ReplayConfig {
  std::size_t capacity = 100000;
  bool prioritized = true;
  double alpha = 0.6;                            // priority exponent
  double epsilon = 1e-6;                         // added to |TD error| before ^alpha
  int observation_size = sim::kObservationSize;  // numbers per observation in a Batch
};

/// A sampled minibatch, laid out for the learner (row-major, batch x observation_size).
struct Batch {
  std::vector<std::size_t> indices;
  std::vector<std::uint64_t> generations;  // to drop priority updates of overwritten slots
  std::vector<float> obs;
  std::vector<std::int64_t> actions;
  std::vector<std::int64_t> refused;    // Transition::refused, -1 for none
  std::vector<std::int64_t> preferred;  // Transition::preferred (-1 for none)
  std::vector<float> rewards;
  std::vector<float> next_obs;
  std::vector<float> terminals;  // 1 for terminal
  std::vector<float> weights;    // importance weights, max-normalised (all 1 when uniform)
  std::size_t size() const { return indices.size(); }
};

/// How one shard's samples weigh in a batch drawn from several shards (the
/// replay of a data-parallel job: each rank samples its share from its own).
/// A sample i of this shard was drawn with P(i) = batch_fraction p_i / (this
/// shard's total priority); its weight (N P(i))^-beta over the largest in any
/// shard, (N P_min)^-beta, is (P(i) / P_min)^-beta: the job's size N cancels.
/// P_min is min_probability, or this shard's own smallest P now if the actor's
/// inserts have lowered it since it was gathered.
struct ShardedReplay {
  double batch_fraction = 1.0;   // this shard's share of the batch
  double min_probability = 0.0;  // the smallest P(i) in any shard
};

/// Where an actor's transitions go: the replay buffer in one process.
class TransitionSink {
 public:
  virtual ~TransitionSink() = default;
  virtual void Add(std::span<const Transition> transitions) = 0;
};

class ReplayBuffer final : public TransitionSink {
 public:
  explicit ReplayBuffer(const ReplayConfig& config);

  /// Appends transitions (overwriting the oldest when full), each at the running
  /// maximum priority so that every new transition is replayed at least once soon.
  void Add(std::span<const Transition> transitions) override;
  void Add(const Transition& t) { Add(std::span<const Transition>(&t, 1)); }

  /// Samples `batch_size` transitions: stratified over the priority mass (one
  /// draw in each of batch_size equal segments) when prioritized, uniform
  /// otherwise. Importance weights w_i = (N P(i))^-beta / max_j w_j, the max over
  /// the whole buffer (from the smallest priority); over every shard with
  /// `shards` (see ShardedReplay). Requires size() > 0.
  void Sample(std::size_t batch_size, double beta, sim::Rng& rng, Batch& out,
              const ShardedReplay* shards = nullptr) const;

  /// This buffer's smallest sampling probability, min p_i / total (prioritized;
  /// 1 / size uniform; 0 when empty): its part of ShardedReplay::min_probability.
  double MinProbability() const;

  /// Sets the priorities of a sampled batch from its TD errors: (|delta| + eps)^alpha.
  /// Slots overwritten since the sample keep their new transition's priority.
  void UpdatePriorities(const Batch& batch, std::span<const float> td_errors);

  std::size_t size() const;
  std::uint64_t total_added() const;
  const ReplayConfig& config() const { return config_; }
  /// A copy of slot i (for tests and inspection).
  Transition Get(std::size_t index) const;
  /// The priority (already ^alpha) of slot i, for tests.
  double Priority(std::size_t index) const;

 private:
  ReplayConfig config_;
  mutable std::mutex mutex_;
  std::vector<Transition> storage_;
  std::vector<std::uint64_t> generation_;  // which write produced each slot
  SumTree tree_;
  double max_priority_ = 1.0;
  std::size_t next_ = 0;
  std::size_t size_ = 0;
  std::uint64_t total_added_ = 0;
};

}  // namespace wingman::rl
