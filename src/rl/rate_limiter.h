// The actor-learner rendezvous of a training stage: the learner may make
// updates_per_env_step updates per environment step once learning_starts steps are
// in (Reverb's sample-to-insert limiter), the actor may run at most one update's
// worth of steps ahead (in lockstep: none, so that each update sees the same
// replay and the actor the same weights in every run), and the actor's progress (steps, finished episodes, an
// error) reaches the learner here. Thread-safe between one actor and one learner.
// No LibTorch.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <vector>

#include "sim/events.h"

namespace wingman::rl {

/// One finished training episode, as metrics.csv records it.
struct EpisodeRecord {
  std::int64_t step = 0;  // env steps when it ended
  int env = 0;
  double reward = 0.0;
  sim::Outcome outcome = sim::Outcome::kOngoing;
  double epsilon = 0.0;
  std::int64_t shield_decisions = 0, shield_overrides = 0;  // behind a training shield
};

class RateLimiter {
 public:
  /// Counting starts at `start_steps` and `start_updates` (a resumed stage), and the
  /// warm-up of learning_starts steps from there (its replay refills).
  RateLimiter(double updates_per_env_step, std::int64_t learning_starts, std::int64_t start_steps,
              std::int64_t start_updates, bool lockstep = false);

  /// The updates the learner may have made once `env_steps` steps are in.
  std::int64_t AllowedUpdates(std::int64_t env_steps) const;

  // --- the actor ---
  /// Blocks while the actor is more than one update's worth of steps ahead of the
  /// learner (in lockstep: while any update is owed). False: stop (no more steps).
  bool WaitToAct();
  /// `env_steps` steps are in now, and these episodes finished.
  void Inserted(std::int64_t env_steps, const std::vector<EpisodeRecord>& finished);
  /// The actor ended, with `error` (null: it made its steps or was stopped).
  void ActorDone(std::exception_ptr error);

  // --- the learner ---
  struct Progress {
    std::int64_t env_steps = 0;
    std::deque<EpisodeRecord> episodes;  // finished since the last Wait
    bool actor_done = false;
    std::exception_ptr actor_error;
    bool interrupted = false;  // `interrupt` was seen set: the actor is stopped
    double waited_s = 0.0;     // how long this call blocked
  };
  /// Blocks until the learner may update, episodes finished, the actor ended, or
  /// `interrupt` (may be null) is set.
  Progress WaitToLearn(const std::atomic<bool>* interrupt);
  /// The learner made an update (its count is now `updates`).
  void Updated(std::int64_t updates);
  /// Whether every step is in, every episode handed over and every allowed update made.
  bool Finished(std::int64_t updates);
  /// Stops the actor (at its next WaitToAct).
  void Stop();
  /// The environment steps in so far.
  std::int64_t EnvSteps();

 private:
  double ratio_;
  std::int64_t learning_starts_;
  std::int64_t warmup_base_;
  std::int64_t base_updates_;
  std::int64_t lead_;  // the updates the actor may be ahead by: 1, or 0 in lockstep
  std::mutex mutex_;
  std::condition_variable changed_;
  std::int64_t env_steps_;
  std::int64_t updates_;
  bool actor_done_ = false;
  bool stop_ = false;
  std::exception_ptr actor_error_;
  std::deque<EpisodeRecord> episodes_;
};

}  // namespace wingman::rl
