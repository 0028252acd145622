// The rectangular assignment problem: give each row a distinct column so that
// the summed score is as high as possible (the Hungarian method with
// potentials, O(rows² · columns)). The bait allocation uses it so that 16 v 16
// costs microseconds instead of an enumeration of orderings.
#pragma once

#include <vector>

namespace wingman::team {

/// `score[r][c]` for rows r < R and columns c < C with R <= C (every row the same
/// length). Returns, for each row, its column; the columns are distinct and the
/// sum of the chosen scores is the maximum over all such assignments. Throws
/// std::invalid_argument when R > C, the rows are ragged or a score is not finite.
std::vector<int> MaxScoreAssignment(const std::vector<std::vector<double>>& score);

}  // namespace wingman::team
