#include "ladder/ratings.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace wingman::ladder {

namespace {

constexpr double kEloScale = 2.302585092994045684 / 400.0;  // ln(10) / 400: Elo points to logits

double Sigmoid(double x) { return x >= 0.0 ? 1.0 / (1.0 + std::exp(-x)) : std::exp(x) / (1.0 + std::exp(x)); }

// log sigma(x), without overflow for large |x|
double LogSigmoid(double x) { return x >= 0.0 ? -std::log1p(std::exp(-x)) : x - std::log1p(std::exp(x)); }

// The fit's free parameters: every rating but the anchor's, then one side term per cell.
struct Layout {
  int policies = 0, cells = 0, anchor = 0;
  int size() const { return policies - 1 + cells; }
  int Rating(int policy) const { return policy == anchor ? -1 : (policy < anchor ? policy : policy - 1); }
  int Side(int cell) const { return policies - 1 + cell; }
};

// One block of games: `wins` (with half the standoffs) and `losses` (the other half)
// at logit x = k (sum of sign * parameter) + offset.
struct Term {
  double wins, losses;
  int plus, minus, side;  // parameter indices, -1: none
  double offset;          // logit contribution of fixed parameters (the anchor)
};

class Objective {
 public:
  Objective(std::span<const CellResults> cells, const FitOptions& o) {
    layout_.policies = cells.empty() ? 0 : cells[0].policies();
    layout_.cells = static_cast<int>(cells.size());
    layout_.anchor = o.anchor;
    if (layout_.policies < 2) throw std::invalid_argument("a ladder needs at least two policies");
    if (o.anchor < 0 || o.anchor >= layout_.policies)
      throw std::invalid_argument("the anchor is not one of the policies");
    for (const CellResults& c : cells)
      if (c.policies() != layout_.policies) throw std::invalid_argument("the cells hold different numbers of policies");
    const double anchor_logit = kEloScale * o.anchor_rating;
    for (int c = 0; c < layout_.cells; ++c) {
      for (int i = 0; i < layout_.policies; ++i) {
        for (int j = 0; j < layout_.policies; ++j) {
          const Tally& t = cells[c].tally[i][j];
          if (i == j || t.episodes() == 0) continue;
          Term term{t.win + 0.5 * t.standoff, t.lose + 0.5 * t.standoff, layout_.Rating(i),
                    layout_.Rating(j),        layout_.Side(c),           0.0};
          if (i == o.anchor) term.offset += anchor_logit;
          if (j == o.anchor) term.offset -= anchor_logit;
          terms_.push_back(term);
        }
      }
      // the side term's prior: virtual drawn games at that side advantage between equals
      terms_.push_back({0.5 * o.prior_draws, 0.5 * o.prior_draws, -1, -1, layout_.Side(c), 0.0});
    }
    // every other policy's prior: virtual drawn games against the anchor, one per side, no side term
    for (int i = 0; i < layout_.policies; ++i) {
      if (i == o.anchor) continue;
      terms_.push_back({o.prior_draws, o.prior_draws, layout_.Rating(i), -1, -1, -anchor_logit});
    }
  }

  const Layout& layout() const { return layout_; }

  double Logit(const Term& t, const std::vector<double>& p) const {
    double x = t.offset;
    if (t.plus >= 0) x += kEloScale * p[t.plus];
    if (t.minus >= 0) x -= kEloScale * p[t.minus];
    if (t.side >= 0) x += kEloScale * p[t.side];
    return x;
  }

  double Value(const std::vector<double>& p) const {
    double ll = 0.0;
    for (const Term& t : terms_) {
      const double x = Logit(t, p);
      ll += t.wins * LogSigmoid(x) + t.losses * LogSigmoid(-x);
    }
    return ll;
  }

  // gradient and the negated Hessian (positive definite), row-major
  void Derivatives(const std::vector<double>& p, std::vector<double>& gradient, std::vector<double>& curvature) const {
    const int n = layout_.size();
    gradient.assign(static_cast<std::size_t>(n), 0.0);
    curvature.assign(static_cast<std::size_t>(n) * n, 0.0);
    for (const Term& t : terms_) {
      const double s = Sigmoid(Logit(t, p));
      const double g = kEloScale * (t.wins - (t.wins + t.losses) * s);
      const double h = kEloScale * kEloScale * (t.wins + t.losses) * s * (1.0 - s);
      const int index[3] = {t.plus, t.minus, t.side};
      const double sign[3] = {1.0, -1.0, 1.0};
      for (int a = 0; a < 3; ++a) {
        if (index[a] < 0) continue;
        gradient[index[a]] += sign[a] * g;
        for (int b = 0; b < 3; ++b)
          if (index[b] >= 0) curvature[static_cast<std::size_t>(index[a]) * n + index[b]] += sign[a] * sign[b] * h;
      }
    }
  }

 private:
  Layout layout_;
  std::vector<Term> terms_;
};

// Solves A x = b for a symmetric positive definite A (Cholesky, on copies).
std::vector<double> Solve(std::vector<double> a, std::vector<double> b) {
  const int n = static_cast<int>(b.size());
  for (int j = 0; j < n; ++j) {
    double d = a[static_cast<std::size_t>(j) * n + j];
    for (int k = 0; k < j; ++k) d -= a[static_cast<std::size_t>(j) * n + k] * a[static_cast<std::size_t>(j) * n + k];
    if (!(d > 0.0)) throw std::runtime_error("the ratings' fit is degenerate (a singular curvature)");
    const double l = std::sqrt(d);
    a[static_cast<std::size_t>(j) * n + j] = l;
    for (int i = j + 1; i < n; ++i) {
      double s = a[static_cast<std::size_t>(i) * n + j];
      for (int k = 0; k < j; ++k) s -= a[static_cast<std::size_t>(i) * n + k] * a[static_cast<std::size_t>(j) * n + k];
      a[static_cast<std::size_t>(i) * n + j] = s / l;
    }
  }
  for (int i = 0; i < n; ++i) {  // L y = b
    for (int k = 0; k < i; ++k) b[i] -= a[static_cast<std::size_t>(i) * n + k] * b[k];
    b[i] /= a[static_cast<std::size_t>(i) * n + i];
  }
  for (int i = n - 1; i >= 0; --i) {  // L^T x = y
    for (int k = i + 1; k < n; ++k) b[i] -= a[static_cast<std::size_t>(k) * n + i] * b[k];
    b[i] /= a[static_cast<std::size_t>(i) * n + i];
  }
  return b;
}

// Damped Newton from `p` (the log-likelihood is concave; the priors make it strictly so).
std::vector<double> Maximise(const Objective& f, std::vector<double> p) {
  std::vector<double> gradient, curvature;
  double value = f.Value(p);
  for (int iteration = 0; iteration < 200; ++iteration) {
    f.Derivatives(p, gradient, curvature);
    const std::vector<double> step = Solve(curvature, gradient);
    double largest = 0.0;
    for (double s : step) largest = std::max(largest, std::abs(s));
    double t = 1.0;
    bool improved = false;
    std::vector<double> next(p.size());
    for (int halving = 0; halving < 40 && !improved; ++halving) {
      for (std::size_t k = 0; k < p.size(); ++k) next[k] = p[k] + t * step[k];
      const double v = f.Value(next);
      improved = v >= value;
      if (improved) {
        value = v;
      } else {
        t *= 0.5;
      }
    }
    if (!improved) break;  // at the maximum to rounding
    p.swap(next);
    if (largest * t < 1e-9) break;
  }
  return p;
}

Ratings Unpack(const Layout& layout, const std::vector<double>& p, double anchor_rating) {
  Ratings r;
  for (int i = 0; i < layout.policies; ++i)
    r.rating.push_back(i == layout.anchor ? anchor_rating : p[layout.Rating(i)]);
  for (int c = 0; c < layout.cells; ++c) r.red_advantage.push_back(p[layout.Side(c)]);
  return r;
}

std::vector<double> Pack(const Layout& layout, const Ratings& r) {
  std::vector<double> p(static_cast<std::size_t>(layout.size()));
  for (int i = 0; i < layout.policies; ++i)
    if (i != layout.anchor) p[layout.Rating(i)] = r.rating[i];
  for (int c = 0; c < layout.cells; ++c) p[layout.Side(c)] = r.red_advantage[c];
  return p;
}

Ratings FitFrom(std::span<const CellResults> cells, const FitOptions& o, const Ratings* start) {
  const Objective f(cells, o);
  std::vector<double> p(static_cast<std::size_t>(f.layout().size()), 0.0);
  if (start != nullptr) {
    p = Pack(f.layout(), *start);
  } else {
    for (int i = 0; i < f.layout().policies; ++i)
      if (i != o.anchor) p[f.layout().Rating(i)] = o.anchor_rating;
  }
  return Unpack(f.layout(), Maximise(f, p), o.anchor_rating);
}

// Uniform in [0, 1) from 53 bits: the same numbers on every platform (unlike std's distributions).
double Uniform01(std::mt19937_64& engine) { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }

Tally Redraw(const Tally& t, std::mt19937_64& engine) {
  Tally out;
  const int n = t.episodes();
  for (int k = 0; k < n; ++k) {
    const double u = Uniform01(engine) * n;
    if (u < t.win) {
      ++out.win;
    } else if (u < t.win + t.standoff) {
      ++out.standoff;
    } else {
      ++out.lose;
    }
  }
  return out;
}

// The `q` quantile of sorted `values` (linear between order statistics).
double Quantile(const std::vector<double>& sorted, double q) {
  const double position = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double w = position - static_cast<double>(below);
  return sorted[below] * (1.0 - w) + sorted[above] * w;
}

}  // namespace

double ExpectedScore(double red, double blue, double h) { return Sigmoid(kEloScale * (red - blue + h)); }

Ratings Fit(std::span<const CellResults> cells, const FitOptions& options) { return FitFrom(cells, options, nullptr); }

RatingsWithIntervals FitWithIntervals(std::span<const CellResults> cells, const FitOptions& options, int resamples,
                                      std::uint64_t seed, double level) {
  if (resamples < 2) throw std::invalid_argument("the bootstrap needs at least two resamples");
  if (!(level > 0.0 && level < 1.0)) throw std::invalid_argument("the interval's level must lie in (0, 1)");
  RatingsWithIntervals out;
  out.estimate = Fit(cells, options);
  const std::size_t policies = out.estimate.rating.size(), cell_count = cells.size();
  std::vector<std::vector<double>> ratings(policies), sides(cell_count);
  std::mt19937_64 engine(seed);
  std::vector<CellResults> redrawn(cells.begin(), cells.end());
  for (int r = 0; r < resamples; ++r) {
    for (std::size_t c = 0; c < cell_count; ++c)
      for (std::size_t i = 0; i < policies; ++i)
        for (std::size_t j = 0; j < policies; ++j) redrawn[c].tally[i][j] = Redraw(cells[c].tally[i][j], engine);
    const Ratings replicate = FitFrom(redrawn, options, &out.estimate);
    for (std::size_t i = 0; i < policies; ++i) ratings[i].push_back(replicate.rating[i]);
    for (std::size_t c = 0; c < cell_count; ++c) sides[c].push_back(replicate.red_advantage[c]);
  }
  const double tail = (1.0 - level) / 2.0;
  auto interval = [&](std::vector<double>& values) {
    std::sort(values.begin(), values.end());
    return Interval{Quantile(values, tail), Quantile(values, 1.0 - tail)};
  };
  for (auto& v : ratings) out.rating.push_back(interval(v));
  for (auto& v : sides) out.red_advantage.push_back(interval(v));
  return out;
}

}  // namespace wingman::ladder
