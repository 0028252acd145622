#include "team/assignment_solver.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace wingman::team {

std::vector<int> MaxScoreAssignment(const std::vector<std::vector<double>>& score) {
  const int rows = static_cast<int>(score.size());
  if (rows == 0) return {};
  const int cols = static_cast<int>(score[0].size());
  if (rows > cols) {
    throw std::invalid_argument("assignment: " + std::to_string(rows) + " rows but only " + std::to_string(cols) +
                                " columns (expected at most as many rows as columns)");
  }
  for (const auto& row : score) {
    if (static_cast<int>(row.size()) != cols) throw std::invalid_argument("assignment: rows of different lengths");
    for (double s : row)
      if (!std::isfinite(s)) throw std::invalid_argument("assignment: a score is not finite");
  }
  // Minimise the cost -score. Rows and columns are 1-based below; column 0 is
  // the virtual start of each augmenting path. u, v: the dual potentials.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> u(rows + 1, 0.0), v(cols + 1, 0.0);
  std::vector<int> row_of(cols + 1, 0), way(cols + 1, 0);
  for (int r = 1; r <= rows; ++r) {
    row_of[0] = r;
    int c0 = 0;
    std::vector<double> slack(cols + 1, kInf);
    std::vector<bool> used(cols + 1, false);
    do {  // grow the alternating tree until it reaches a free column
      used[c0] = true;
      const int r0 = row_of[c0];
      double delta = kInf;
      int c1 = 0;
      for (int c = 1; c <= cols; ++c) {
        if (used[c]) continue;
        const double reduced = -score[r0 - 1][c - 1] - u[r0] - v[c];
        if (reduced < slack[c]) {
          slack[c] = reduced;
          way[c] = c0;
        }
        if (slack[c] < delta) {
          delta = slack[c];
          c1 = c;
        }
      }
      for (int c = 0; c <= cols; ++c) {
        if (used[c]) {
          u[row_of[c]] += delta;
          v[c] -= delta;
        } else {
          slack[c] -= delta;
        }
      }
      c0 = c1;
    } while (row_of[c0] != 0);
    do {  // flip the path
      const int c1 = way[c0];
      row_of[c0] = row_of[c1];
      c0 = c1;
    } while (c0 != 0);
  }
  std::vector<int> column(rows, -1);
  for (int c = 1; c <= cols; ++c)
    if (row_of[c] != 0) column[row_of[c] - 1] = c - 1;
  return column;
}

}  // namespace wingman::team
