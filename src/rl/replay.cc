#include "rl/replay.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wingman::rl {

ReplayBuffer::ReplayBuffer(const ReplayConfig& config)
    : config_(config), storage_(config.capacity), generation_(config.capacity, 0), tree_(config.capacity) {
  if (config.observation_size < 1 || config.observation_size > sim::kMaxObservationSize)
    throw std::invalid_argument("replay: observations of " + std::to_string(config.observation_size) +
                                " numbers (expected 1 to " + std::to_string(sim::kMaxObservationSize) + ")");
}

void ReplayBuffer::Add(std::span<const Transition> transitions) {
  const std::lock_guard lock(mutex_);
  for (const Transition& t : transitions) {
    storage_[next_] = t;
    generation_[next_] = ++total_added_;
    if (config_.prioritized) tree_.Set(next_, max_priority_);
    next_ = (next_ + 1) % config_.capacity;
    size_ = std::min(size_ + 1, config_.capacity);
  }
}

void ReplayBuffer::Sample(std::size_t batch_size, double beta, sim::Rng& rng, Batch& out,
                          const ShardedReplay* shards) const {
  const std::size_t kObs = static_cast<std::size_t>(config_.observation_size);
  out.indices.resize(batch_size);
  out.generations.resize(batch_size);
  out.obs.resize(batch_size * kObs);
  out.next_obs.resize(batch_size * kObs);
  out.actions.resize(batch_size);
  out.refused.resize(batch_size);
  out.preferred.resize(batch_size);
  out.rewards.resize(batch_size);
  out.terminals.resize(batch_size);
  out.weights.assign(batch_size, 1.0f);

  const std::lock_guard lock(mutex_);
  assert(size_ > 0);
  if (config_.prioritized) {
    const double total = tree_.Total();
    const double segment = total / static_cast<double>(batch_size);
    // w_i = (N P_i)^-beta / (N P_min)^-beta: the largest weight belongs to the
    // smallest priority. One buffer: N its size. Shards: N cancels, P_min is the
    // job's, or this shard's own if its inserts lowered it since it was gathered.
    const double fraction = shards != nullptr ? shards->batch_fraction : 1.0;
    const double n = static_cast<double>(size_);
    const double max_weight = std::pow(n * tree_.Min() / total, -beta);
    const double p_min = shards != nullptr ? std::min(shards->min_probability, fraction * tree_.Min() / total) : 0.0;
    auto weight = [&](double p) {
      return shards != nullptr ? std::pow(p / p_min, -beta) : std::pow(n * p, -beta) / max_weight;
    };
    for (std::size_t b = 0; b < batch_size; ++b) {
      const double mass = std::min((static_cast<double>(b) + rng.Uniform01()) * segment, std::nextafter(total, 0.0));
      const std::size_t i = tree_.Find(mass);
      out.indices[b] = i;
      out.weights[b] = static_cast<float>(weight(fraction * tree_.Get(i) / total));
    }
  } else {
    for (std::size_t b = 0; b < batch_size; ++b) out.indices[b] = rng.UniformInt(size_);
  }
  for (std::size_t b = 0; b < batch_size; ++b) {
    const std::size_t i = out.indices[b];
    const Transition& t = storage_[i];
    out.generations[b] = generation_[i];
    std::copy_n(t.obs.begin(), kObs, out.obs.begin() + b * kObs);
    std::copy_n(t.next_obs.begin(), kObs, out.next_obs.begin() + b * kObs);
    out.actions[b] = t.action;
    out.refused[b] = t.refused;
    out.preferred[b] = t.preferred;
    out.rewards[b] = t.reward;
    out.terminals[b] = t.terminal ? 1.0f : 0.0f;
  }
}

void ReplayBuffer::UpdatePriorities(const Batch& batch, std::span<const float> td_errors) {
  if (!config_.prioritized) return;
  assert(td_errors.size() == batch.size());
  const std::lock_guard lock(mutex_);
  for (std::size_t b = 0; b < batch.size(); ++b) {
    const std::size_t i = batch.indices[b];
    if (generation_[i] != batch.generations[b]) continue;  // overwritten meanwhile
    const double p = std::pow(std::abs(static_cast<double>(td_errors[b])) + config_.epsilon, config_.alpha);
    if (!std::isfinite(p))
      throw std::invalid_argument("replay: a non-finite priority from TD error " + std::to_string(td_errors[b]));
    tree_.Set(i, p);
    max_priority_ = std::max(max_priority_, p);
  }
}

double ReplayBuffer::MinProbability() const {
  const std::lock_guard lock(mutex_);
  if (size_ == 0) return 0.0;
  return config_.prioritized ? tree_.Min() / tree_.Total() : 1.0 / static_cast<double>(size_);
}

std::size_t ReplayBuffer::size() const {
  const std::lock_guard lock(mutex_);
  return size_;
}

std::uint64_t ReplayBuffer::total_added() const {
  const std::lock_guard lock(mutex_);
  return total_added_;
}

Transition ReplayBuffer::Get(std::size_t index) const {
  const std::lock_guard lock(mutex_);
  return storage_[index];
}

double ReplayBuffer::Priority(std::size_t index) const {
  const std::lock_guard lock(mutex_);
  return tree_.Get(index);
}

}  // namespace wingman::rl
