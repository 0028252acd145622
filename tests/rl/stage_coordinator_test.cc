#include "rl/stage_coordinator.h"

#include <gtest/gtest.h>

#include <atomic>

namespace wingman::rl {
namespace {

std::deque<EpisodeRecord> TwoEpisodes() {
  return {{30, 1, 0.0, sim::Outcome::kWin, 0.0}, {20, 0, 0.0, sim::Outcome::kLose, 0.0}};
}

TEST(StageCoordinator, OneProcessRecordsEpisodesAsTheyComeAndSamplesItsWholeReplay) {
  const std::unique_ptr<StageCoordinator> one = MakeCoordinator(dist::Local(), 1.0);
  EXPECT_TRUE(one->root());
  EXPECT_EQ(one->ranks(), 1);
  std::atomic<bool> interrupt{false};
  EXPECT_EQ(one->LimiterInterrupt(&interrupt), &interrupt);  // the limiter stops the actor itself
  std::deque<EpisodeRecord> finished = TwoEpisodes();
  const std::vector<EpisodeRecord> now = one->Finished(finished);
  EXPECT_TRUE(finished.empty());
  ASSERT_EQ(now.size(), 2u);
  EXPECT_EQ(now[0].step, 30);  // as they came
  ReplayBuffer replay(ReplayConfig{});
  EXPECT_FALSE(one->ReadyToUpdate(replay));  // nothing to sample yet
  replay.Add(Transition{});
  EXPECT_TRUE(one->ReadyToUpdate(replay));
  const UpdateRound round = one->BeforeUpdate(false, replay);
  EXPECT_FALSE(round.stop);
  EXPECT_FALSE(round.shards.has_value());
  EXPECT_TRUE(round.episodes.empty());
  EXPECT_TRUE(one->BeforeUpdate(true, replay).stop);
  bool computed = false;
  one->CheckInStep(
      [&] {
        computed = true;
        return std::uint64_t{1};
      },
      2);
  EXPECT_FALSE(computed);  // no other rank to compare with
  EXPECT_TRUE(one->Drain().empty());
}

// A data-parallel rank (here the only rank of a local communicator) keeps its
// episodes until the next round, which hands them over in step order.
TEST(StageCoordinator, ARankHandsItsEpisodesOverAtTheNextRound) {
  DataParallelCoordinator rank(dist::Local(), 0.5);
  EXPECT_EQ(rank.LimiterInterrupt(nullptr), nullptr);
  std::atomic<bool> interrupt{true};
  EXPECT_EQ(rank.LimiterInterrupt(&interrupt), nullptr);  // learnt of together, at a round
  std::deque<EpisodeRecord> finished = TwoEpisodes();
  EXPECT_TRUE(rank.Finished(finished).empty());
  EXPECT_TRUE(finished.empty());
  ReplayBuffer replay(ReplayConfig{});
  EXPECT_TRUE(rank.ReadyToUpdate(replay));  // an empty shard still takes part in the round
  replay.Add(Transition{});
  const UpdateRound round = rank.BeforeUpdate(false, replay);
  ASSERT_EQ(round.episodes.size(), 2u);
  EXPECT_EQ(round.episodes[0].step, 20);
  ASSERT_TRUE(round.shards.has_value());
  EXPECT_EQ(round.shards->batch_fraction, 0.5);
  std::deque<EpisodeRecord> later = {{40, 0, 0.0, sim::Outcome::kWin, 0.0}};
  rank.Finished(later);
  const std::vector<EpisodeRecord> drained = rank.Drain();
  ASSERT_EQ(drained.size(), 1u);
  EXPECT_EQ(drained[0].step, 40);
}

}  // namespace
}  // namespace wingman::rl
