// Ratings from a cross-play ladder (beyond the paper): Bradley-Terry / Elo fitted
// by maximum likelihood, with a side term, and bootstrap confidence intervals.
//
// Red policy i against blue policy j in cell c (a scenario and a time limit) scores
// 1 for a red win, 1/2 for a standoff and 0 for a loss, with expected score
//   E = 1 / (1 + 10^(-(R_i - R_j + h_c) / 400)),
// R in Elo points and h_c the cell's red advantage (red's and blue's starts differ).
// The fit maximises sum (wins + standoffs / 2) log E + (losses + standoffs / 2) log (1 - E)
// with the anchor's rating fixed. A policy that won or lost every episode would have
// no finite maximum, so every other policy also plays `prior_draws` virtual drawn
// games against the anchor on each side, at no side advantage: a weak pull towards
// the anchor, worth prior_draws / (its real episodes) of the evidence. No torch, no
// simulator: plain numbers in, numbers out.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace wingman::ladder {

/// Episodes of one red policy against one blue policy in one cell, from red's side.
struct Tally {
  int win = 0, standoff = 0, lose = 0;
  int episodes() const { return win + standoff + lose; }
};

/// One cell's results: tally[red][blue] over the n policies (the diagonal unused).
struct CellResults {
  std::vector<std::vector<Tally>> tally;
  explicit CellResults(int policies = 0)
      : tally(static_cast<std::size_t>(policies), std::vector<Tally>(static_cast<std::size_t>(policies))) {}
  int policies() const { return static_cast<int>(tally.size()); }
};

struct FitOptions {
  int anchor = 0;  // the policy whose rating is fixed
  double anchor_rating = 1000.0;
  double prior_draws = 1.0;  // virtual drawn games of every other policy against the anchor, per side
};

struct Ratings {
  std::vector<double> rating;         // by policy, Elo points
  std::vector<double> red_advantage;  // by cell, Elo points
};

/// The maximum-likelihood ratings over `cells` (one rating per policy shared by
/// every cell, one side term per cell). Throws std::invalid_argument when the
/// cells disagree on the number of policies, there are fewer than two, or the
/// anchor is out of range.
Ratings Fit(std::span<const CellResults> cells, const FitOptions& options);

struct Interval {
  double low = 0.0, high = 0.0;
};

struct RatingsWithIntervals {
  Ratings estimate;
  std::vector<Interval> rating;         // by policy (the anchor's is a point)
  std::vector<Interval> red_advantage;  // by cell
};

/// Fit, plus `level` percentile intervals from `resamples` bootstrap replicates:
/// each replicate redraws every (cell, red, blue) block's episodes with
/// replacement (as many as it had) and refits. The same seed gives the same bytes.
RatingsWithIntervals FitWithIntervals(std::span<const CellResults> cells, const FitOptions& options, int resamples,
                                      std::uint64_t seed, double level = 0.95);

/// The expected score of a red rated `red` against a blue rated `blue` at side advantage `h`.
double ExpectedScore(double red, double blue, double h);

}  // namespace wingman::ladder
