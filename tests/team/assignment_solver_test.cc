#include "team/assignment_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

namespace wingman::team {
namespace {

// The best sum by enumerating every ordering of the columns (small sizes only).
double BruteForceBest(const std::vector<std::vector<double>>& score) {
  const std::size_t rows = score.size(), cols = score[0].size();
  std::vector<int> order(cols);
  std::iota(order.begin(), order.end(), 0);
  double best = -std::numeric_limits<double>::infinity();
  do {
    double s = 0.0;
    for (std::size_t r = 0; r < rows; ++r) s += score[r][order[r]];
    best = std::max(best, s);
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

TEST(AssignmentSolver, MatchesEnumerationOnRandomRectangularProblems) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int cols = 1 + trial % 7, rows = 1 + static_cast<int>(rng() % cols);
    std::vector<std::vector<double>> score(rows, std::vector<double>(cols));
    for (auto& row : score)
      for (double& s : row) s = trial % 3 == 0 ? std::round(u(rng)) : u(rng);  // integers give ties
    const std::vector<int> column = MaxScoreAssignment(score);
    ASSERT_EQ(static_cast<int>(column.size()), rows);
    std::vector<int> sorted = column;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << "columns repeat";
    double sum = 0.0;
    for (int r = 0; r < rows; ++r) {
      ASSERT_GE(column[r], 0);
      ASSERT_LT(column[r], cols);
      sum += score[r][column[r]];
    }
    EXPECT_NEAR(sum, BruteForceBest(score), 1e-9) << "trial " << trial;
  }
}

TEST(AssignmentSolver, PrefersTheJointBestOverEachRowsGreedyChoice) {
  // row 0 alone would take column 0, but then row 1 loses 10
  const std::vector<int> column = MaxScoreAssignment({{5.0, 4.0}, {10.0, 0.0}});
  EXPECT_EQ(column, (std::vector<int>{1, 0}));
}

TEST(AssignmentSolver, RejectsMoreRowsThanColumnsRaggedRowsAndNonFiniteScores) {
  EXPECT_THROW(MaxScoreAssignment({{1.0}, {2.0}}), std::invalid_argument);
  EXPECT_THROW(MaxScoreAssignment({{1.0, 2.0}, {2.0}}), std::invalid_argument);
  EXPECT_THROW(MaxScoreAssignment({{1.0, std::nan("")}}), std::invalid_argument);
  EXPECT_TRUE(MaxScoreAssignment({}).empty());
}

TEST(AssignmentSolver, SolvesSixteenBySixteen) {
  std::vector<std::vector<double>> score(16, std::vector<double>(16));
  for (int r = 0; r < 16; ++r)
    for (int c = 0; c < 16; ++c) score[r][c] = (r == (c * 5) % 16) ? 1.0 : 0.0;  // one perfect matching
  const std::vector<int> column = MaxScoreAssignment(score);
  double sum = 0.0;
  for (int r = 0; r < 16; ++r) sum += score[r][column[r]];
  EXPECT_DOUBLE_EQ(sum, 16.0);
}

}  // namespace
}  // namespace wingman::team
