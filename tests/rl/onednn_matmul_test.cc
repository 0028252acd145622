#include "rl/onednn_matmul.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace wingman::rl {
namespace {

// op(x)[r][c] for a row-major x stored rows x cols (cols x rows when transposed).
float At(const std::vector<float>& x, bool transposed, std::int64_t r, std::int64_t c, std::int64_t rows,
         std::int64_t cols) {
  return transposed ? x[static_cast<std::size_t>(c * rows + r)] : x[static_cast<std::size_t>(r * cols + c)];
}

void ExpectMatchesTheDefinition(std::int64_t m, std::int64_t n, std::int64_t k, bool transpose_a, bool transpose_b,
                                int threads = 1) {
  std::mt19937 rng(static_cast<unsigned>(m * 31 + n * 7 + k));
  std::normal_distribution<float> normal;
  std::vector<float> a(static_cast<std::size_t>(m * k)), b(static_cast<std::size_t>(k * n));
  for (float& x : a) x = normal(rng);
  for (float& x : b) x = normal(rng);
  std::vector<float> c(static_cast<std::size_t>(m * n), std::nanf(""));
  OneDnnMatmul(a.data(), transpose_a, b.data(), transpose_b, c.data(), m, n, k, threads);
  for (std::int64_t i = 0; i < m; ++i) {
    for (std::int64_t j = 0; j < n; ++j) {
      double sum = 0.0, magnitude = 0.0;
      for (std::int64_t p = 0; p < k; ++p) {
        const double term = double(At(a, transpose_a, i, p, m, k)) * At(b, transpose_b, p, j, k, n);
        sum += term;
        magnitude += std::abs(term);
      }
      ASSERT_NEAR(c[static_cast<std::size_t>(i * n + j)], sum, 1e-5 * magnitude + 1e-6)
          << m << "x" << n << "x" << k << " transposes " << transpose_a << transpose_b << " at " << i << "," << j;
    }
  }
}

TEST(OneDnnMatmul, EveryTransposeIsTheProductItNames) {
  for (bool ta : {false, true})
    for (bool tb : {false, true}) ExpectMatchesTheDefinition(37, 19, 23, ta, tb);
}

TEST(OneDnnMatmul, TheLearnersShapesAndTheNarrowOnes) {
  ExpectMatchesTheDefinition(64, 15, 512, false, true);    // the action layer's forward
  ExpectMatchesTheDefinition(15, 512, 64, true, false);    // its weight gradient
  ExpectMatchesTheDefinition(64, 512, 13, false, true);    // the input layer
  ExpectMatchesTheDefinition(256, 128, 96, false, false);  // a delta through a wide layer
}

TEST(OneDnnMatmul, AShapeSeenBeforeReusesItsPrimitiveWithNewData) {
  ExpectMatchesTheDefinition(37, 19, 23, false, true);
  ExpectMatchesTheDefinition(37, 19, 23, false, true);
}

TEST(OneDnnMatmul, TwoThreadsGiveTheSameProduct) {
  ExpectMatchesTheDefinition(300, 200, 100, false, true, 2);
  ExpectMatchesTheDefinition(300, 200, 100, true, false, 2);
}

TEST(OneDnnMatmul, NamesTheImplementationItRuns) { EXPECT_NE(OneDnnMatmulKernel(), "unavailable"); }

}  // namespace
}  // namespace wingman::rl
