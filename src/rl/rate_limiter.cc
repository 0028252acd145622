#include "rl/rate_limiter.h"

#include <chrono>
#include <cmath>

namespace wingman::rl {

RateLimiter::RateLimiter(double updates_per_env_step, std::int64_t learning_starts, std::int64_t start_steps,
                         std::int64_t start_updates, bool lockstep)
    : ratio_(updates_per_env_step),
      learning_starts_(learning_starts),
      warmup_base_(start_steps),
      base_updates_(start_updates),
      lead_(lockstep ? 0 : 1),
      env_steps_(start_steps),
      updates_(start_updates) {}

std::int64_t RateLimiter::AllowedUpdates(std::int64_t env_steps) const {
  const std::int64_t steps = env_steps - warmup_base_;
  if (steps < learning_starts_) return base_updates_;
  return base_updates_ + static_cast<std::int64_t>(std::floor(static_cast<double>(steps - learning_starts_) * ratio_));
}

bool RateLimiter::WaitToAct() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return stop_ || AllowedUpdates(env_steps_) <= updates_ + lead_; });
  return !stop_;
}

void RateLimiter::Inserted(std::int64_t env_steps, const std::vector<EpisodeRecord>& finished) {
  {
    const std::lock_guard lock(mutex_);
    env_steps_ = env_steps;
    episodes_.insert(episodes_.end(), finished.begin(), finished.end());
  }
  changed_.notify_all();
}

void RateLimiter::ActorDone(std::exception_ptr error) {
  {
    const std::lock_guard lock(mutex_);
    actor_done_ = true;
    if (error && !actor_error_) actor_error_ = error;
  }
  changed_.notify_all();
}

RateLimiter::Progress RateLimiter::WaitToLearn(const std::atomic<bool>* interrupt) {
  std::unique_lock lock(mutex_);
  const auto started = std::chrono::steady_clock::now();
  changed_.wait(lock, [&] {
    return actor_done_ || AllowedUpdates(env_steps_) > updates_ || !episodes_.empty() ||
           (interrupt && interrupt->load());
  });
  Progress p;
  p.waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  p.env_steps = env_steps_;
  p.episodes.swap(episodes_);
  p.actor_done = actor_done_;
  p.actor_error = actor_error_;
  if (interrupt && interrupt->load()) {
    stop_ = true;
    p.interrupted = true;
  }
  lock.unlock();
  if (p.interrupted) changed_.notify_all();
  return p;
}

void RateLimiter::Updated(std::int64_t updates) {
  {
    const std::lock_guard lock(mutex_);
    updates_ = updates;
  }
  changed_.notify_all();
}

bool RateLimiter::Finished(std::int64_t updates) {
  const std::lock_guard lock(mutex_);
  return actor_done_ && episodes_.empty() && AllowedUpdates(env_steps_) <= updates;
}

void RateLimiter::Stop() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
}

std::int64_t RateLimiter::EnvSteps() {
  const std::lock_guard lock(mutex_);
  return env_steps_;
}

}  // namespace wingman::rl
