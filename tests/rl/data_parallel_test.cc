#include "rl/data_parallel.h"

#include <gtest/gtest.h>

namespace wingman::rl {
namespace {

TEST(DataParallel, EpisodesPackAndUnpackExactly) {
  const std::vector<EpisodeRecord> episodes = {{123, 5, -3.25, sim::Outcome::kLose, 0.4, 900, 31},
                                               {(std::int64_t{1} << 40) + 7, 0, 0.1, sim::Outcome::kWin, 1e-9}};
  const std::vector<EpisodeRecord> back = UnpackEpisodes(PackEpisodes(episodes));
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back[i].step, episodes[i].step);
    EXPECT_EQ(back[i].env, episodes[i].env);
    EXPECT_EQ(back[i].reward, episodes[i].reward);
    EXPECT_EQ(back[i].outcome, episodes[i].outcome);
    EXPECT_EQ(back[i].epsilon, episodes[i].epsilon);
    EXPECT_EQ(back[i].shield_decisions, episodes[i].shield_decisions);  // the training shield's counts too
    EXPECT_EQ(back[i].shield_overrides, episodes[i].shield_overrides);
  }
}

TEST(DataParallel, OneRankRoundHandsItsEpisodesOverInStepOrderAndKeepsItsShard) {
  ReplayBuffer replay(ReplayConfig{});
  Transition t;
  replay.Add(t);
  replay.Add(t);
  std::vector<EpisodeRecord> pending = {{30, 1, 0.0, sim::Outcome::kWin, 0.0}, {20, 0, 0.0, sim::Outcome::kLose, 0.0}};
  const UpdateRound round = AgreeOnUpdate(dist::Local(), false, replay, 1.0, pending);
  EXPECT_FALSE(round.stop);
  EXPECT_TRUE(pending.empty());
  ASSERT_EQ(round.episodes.size(), 2u);
  EXPECT_EQ(round.episodes[0].step, 20);
  ASSERT_TRUE(round.shards.has_value());
  EXPECT_EQ(round.shards->min_probability, 0.5);  // equal priorities: 1 / 2
  EXPECT_TRUE(AgreeOnUpdate(dist::Local(), true, replay, 1.0, pending).stop);
}

}  // namespace
}  // namespace wingman::rl
