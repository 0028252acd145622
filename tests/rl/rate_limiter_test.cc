#include "rl/rate_limiter.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>

namespace wingman::rl {
namespace {

TEST(RateLimiter, AllowsUpdatesAtTheRatioAfterTheWarmUp) {
  const RateLimiter fresh(0.25, 100, 0, 0);
  EXPECT_EQ(fresh.AllowedUpdates(0), 0);
  EXPECT_EQ(fresh.AllowedUpdates(99), 0);
  EXPECT_EQ(fresh.AllowedUpdates(100), 0);
  EXPECT_EQ(fresh.AllowedUpdates(104), 1);
  EXPECT_EQ(fresh.AllowedUpdates(500), 100);
  // resumed at 1000 steps and 40 updates: the warm-up refills from there
  const RateLimiter resumed(0.25, 100, 1000, 40);
  EXPECT_EQ(resumed.AllowedUpdates(1050), 40);
  EXPECT_EQ(resumed.AllowedUpdates(1104), 41);
}

// An actor thread inserting 4 steps at a time and a learner updating whenever
// allowed: the learner never gets ahead of the ratio, the actor never more than
// one update's worth (plus one insertion) ahead of the learner, and every episode
// reaches the learner once.
TEST(RateLimiter, HoldsTheRatioBetweenAnActorAndALearnerThread) {
  constexpr std::int64_t kSteps = 4000, kBatch = 4;
  RateLimiter limiter(0.5, 40, 0, 0);
  std::atomic<std::int64_t> updates{0};
  std::atomic<bool> ahead_too_far{false};
  std::thread actor([&] {
    std::int64_t steps = 0;
    while (steps < kSteps && limiter.WaitToAct()) {
      // allowed to act: at most one update's worth of steps ahead of the learner
      if (limiter.AllowedUpdates(steps) > updates.load() + 1) ahead_too_far = true;
      steps += kBatch;
      std::vector<EpisodeRecord> finished;
      if (steps % 100 == 0) finished.push_back({steps, 0, 1.0, sim::Outcome::kWin, 0.1});
      limiter.Inserted(steps, finished);
    }
    limiter.ActorDone(nullptr);
  });
  std::int64_t episodes = 0;
  while (true) {
    RateLimiter::Progress p = limiter.WaitToLearn(nullptr);
    episodes += static_cast<std::int64_t>(p.episodes.size());
    if (limiter.AllowedUpdates(p.env_steps) > updates.load()) {
      ASSERT_LE(updates.load() + 1, limiter.AllowedUpdates(limiter.EnvSteps()));
      limiter.Updated(++updates);
    } else if (limiter.Finished(updates.load())) {
      break;
    }
  }
  actor.join();
  EXPECT_FALSE(ahead_too_far);
  EXPECT_EQ(limiter.EnvSteps(), kSteps);
  EXPECT_EQ(updates.load(), limiter.AllowedUpdates(kSteps));
  EXPECT_EQ(episodes, kSteps / 100);
}

// In lockstep the actor never steps while an update is owed: every update is made
// at the first insertion that owes it, with nothing inserted since, so the replay
// an update samples and the weights an actor step flies never depend on timing.
TEST(RateLimiter, InLockstepEveryUpdateSeesTheStepsThatOweIt) {
  constexpr std::int64_t kSteps = 4000, kBatch = 8;
  for (const bool lockstep : {true, false}) {
    RateLimiter limiter(0.3, 40, 0, 0, lockstep);
    std::atomic<std::int64_t> updates{0};
    std::thread actor([&] {
      for (std::int64_t steps = 0; steps < kSteps && limiter.WaitToAct();) {
        steps += kBatch;
        limiter.Inserted(steps, {});
        std::this_thread::yield();
      }
      limiter.ActorDone(nullptr);
    });
    std::vector<std::int64_t> seen;  // the env steps in when each update was made
    while (true) {
      const RateLimiter::Progress p = limiter.WaitToLearn(nullptr);
      if (limiter.AllowedUpdates(p.env_steps) > updates.load()) {
        seen.push_back(limiter.EnvSteps());
        std::this_thread::yield();  // an actor allowed ahead would step now
        limiter.Updated(++updates);
      } else if (limiter.Finished(updates.load())) {
        break;
      }
    }
    actor.join();
    ASSERT_EQ(updates.load(), limiter.AllowedUpdates(kSteps));
    if (!lockstep) continue;  // free-running: where each update falls is timing's
    std::int64_t steps = 0;
    for (std::size_t u = 0; u < seen.size(); ++u) {
      while (limiter.AllowedUpdates(steps) <= static_cast<std::int64_t>(u)) steps += kBatch;
      EXPECT_EQ(seen[u], steps) << "update " << u + 1;
    }
  }
}

TEST(RateLimiter, AnInterruptStopsTheActorAndAnActorErrorReachesTheLearner) {
  RateLimiter limiter(1.0, 0, 0, 0);
  std::atomic<bool> interrupt{true};
  const RateLimiter::Progress p = limiter.WaitToLearn(&interrupt);
  EXPECT_TRUE(p.interrupted);
  EXPECT_FALSE(limiter.WaitToAct());  // stopped

  RateLimiter failing(1.0, 0, 0, 0);
  std::thread actor([&] { failing.ActorDone(std::make_exception_ptr(std::runtime_error("env exploded"))); });
  actor.join();
  const RateLimiter::Progress q = failing.WaitToLearn(nullptr);
  ASSERT_TRUE(q.actor_done);
  ASSERT_TRUE(q.actor_error);
  EXPECT_THROW(std::rethrow_exception(q.actor_error), std::runtime_error);
}

}  // namespace
}  // namespace wingman::rl
