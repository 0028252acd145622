#include "ladder/ratings.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <vector>

namespace wingman::ladder {
namespace {

// Episodes drawn from known ratings and side terms: red wins with probability E,
// else a standoff with probability `standoff` of the rest, else loses. (The fit
// models the expected score; standoffs count half.)
std::vector<CellResults> Simulate(const std::vector<double>& ratings, const std::vector<double>& sides, int episodes,
                                  std::mt19937_64& engine, double standoff = 0.0) {
  const int n = static_cast<int>(ratings.size());
  std::vector<CellResults> cells;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (double h : sides) {
    CellResults cell(n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        // a standoff takes half a win and half a loss, so E stays the expected score
        const double e = ExpectedScore(ratings[i], ratings[j], h);
        const double draw = standoff * 2.0 * std::min(e, 1.0 - e);
        for (int k = 0; k < episodes; ++k) {
          const double x = u(engine);
          Tally& t = cell.tally[i][j];
          if (x < draw) {
            ++t.standoff;
          } else if (x < draw + (e - draw / 2.0)) {
            ++t.win;
          } else {
            ++t.lose;
          }
        }
      }
    }
    cells.push_back(cell);
  }
  return cells;
}

TEST(Ratings, ExpectedScoreIsElos) {
  EXPECT_DOUBLE_EQ(ExpectedScore(1000, 1000, 0), 0.5);
  EXPECT_NEAR(ExpectedScore(1400, 1000, 0), 10.0 / 11.0, 1e-12);  // 400 points: 10 to 1
  EXPECT_NEAR(ExpectedScore(1000, 1000, 400), 10.0 / 11.0, 1e-12);
  EXPECT_NEAR(ExpectedScore(1000, 1200, 0) + ExpectedScore(1200, 1000, 0), 1.0, 1e-12);
}

TEST(Ratings, FitsRecoverTheRatingsAndSidesTheEpisodesWereDrawnFrom) {
  const std::vector<double> truth = {1000, 1150, 880, 1300}, sides = {60, -30};
  std::mt19937_64 engine(31);
  const std::vector<CellResults> cells = Simulate(truth, sides, 400, engine, 0.4);
  const RatingsWithIntervals r = FitWithIntervals(cells, {}, 1000, 7);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_NEAR(r.estimate.rating[i], truth[i], 30.0) << i;
    EXPECT_LE(r.rating[i].low, truth[i]) << i;
    EXPECT_GE(r.rating[i].high, truth[i]) << i;
  }
  for (std::size_t c = 0; c < sides.size(); ++c) {
    EXPECT_NEAR(r.estimate.red_advantage[c], sides[c], 20.0) << c;
    EXPECT_LE(r.red_advantage[c].low, sides[c]) << c;
    EXPECT_GE(r.red_advantage[c].high, sides[c]) << c;
  }
}

TEST(Ratings, TheAnchorHoldsWhereverItIs) {
  const std::vector<double> truth = {1200, 900, 1000};
  std::mt19937_64 engine(5);
  const std::vector<CellResults> cells = Simulate(truth, {0}, 200, engine);
  for (int anchor = 0; anchor < 3; ++anchor) {
    FitOptions o;
    o.anchor = anchor;
    o.anchor_rating = 1000.0;
    const RatingsWithIntervals r = FitWithIntervals(cells, o, 200, 3);
    EXPECT_EQ(r.estimate.rating[anchor], 1000.0);
    EXPECT_EQ(r.rating[anchor].low, 1000.0);
    EXPECT_EQ(r.rating[anchor].high, 1000.0);
    // the differences do not depend on the anchor (beyond the weak prior towards it)
    EXPECT_NEAR(r.estimate.rating[0] - r.estimate.rating[1], truth[0] - truth[1], 60.0) << anchor;
  }
}

TEST(Ratings, APolicyThatWinsEveryEpisodeStillGetsAFiniteRating) {
  CellResults cell(2);
  cell.tally[0][1] = {0, 0, 20};  // the anchor loses every episode, on both sides
  cell.tally[1][0] = {20, 0, 0};
  const Ratings r = Fit(std::vector<CellResults>{cell}, {});
  EXPECT_TRUE(std::isfinite(r.rating[1]));
  EXPECT_GT(r.rating[1], 1400.0);  // far above, pulled back only by the two virtual draws
}

TEST(Ratings, EvenResultsGiveEveryPolicyTheAnchorsRating) {
  CellResults cell(3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) cell.tally[i][j] = {5, 10, 5};
  const Ratings r = Fit(std::vector<CellResults>{cell}, {});
  for (double rating : r.rating) EXPECT_NEAR(rating, 1000.0, 1e-6);
  EXPECT_NEAR(r.red_advantage[0], 0.0, 1e-6);
}

TEST(Ratings, BadInputIsRefused) {
  EXPECT_THROW(Fit(std::vector<CellResults>{CellResults(1)}, {}), std::invalid_argument);
  FitOptions far;
  far.anchor = 3;
  EXPECT_THROW(Fit(std::vector<CellResults>{CellResults(2)}, far), std::invalid_argument);
  EXPECT_THROW(Fit(std::vector<CellResults>{CellResults(2), CellResults(3)}, {}), std::invalid_argument);
  EXPECT_THROW(FitWithIntervals(std::vector<CellResults>{CellResults(2)}, {}, 1, 1), std::invalid_argument);
}

// The percentile bootstrap's 95 % intervals, over 400 synthetic ladders drawn from
// known ratings, cover each true rating 95 % +- 3 points of the time.
TEST(Ratings, TheBootstrapIntervalsCoverTheTruthNineteenTimesInTwenty) {
  const std::vector<double> truth = {1000, 1100, 850, 1250};
  constexpr int kLadders = 400;
  std::vector<int> covered(truth.size(), 0);
  std::mt19937_64 engine(2024);
  for (int ladder = 0; ladder < kLadders; ++ladder) {
    const std::vector<CellResults> cells = Simulate(truth, {40}, 100, engine, 0.3);
    const RatingsWithIntervals r = FitWithIntervals(cells, {}, 1000, 1000 + ladder);
    for (std::size_t i = 1; i < truth.size(); ++i)
      covered[i] += r.rating[i].low <= truth[i] && truth[i] <= r.rating[i].high ? 1 : 0;
  }
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const double rate = 100.0 * covered[i] / kLadders;
    std::printf("coverage of policy %zu's rating: %.2f %%\n", i, rate);
    EXPECT_GE(rate, 92.0) << "policy " << i;
    EXPECT_LE(rate, 98.0) << "policy " << i;
  }
}

}  // namespace
}  // namespace wingman::ladder
