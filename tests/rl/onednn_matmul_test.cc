#include "rl/onednn_matmul.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

namespace wingman::rl {
namespace {

// op(x)[r][c] for a row-major x stored rows x cols (cols x rows when transposed).
float At(const std::vector<float>& x, bool transposed, std::int64_t r, std::int64_t c, std::int64_t rows,
         std::int64_t cols) {
  return transposed ? x[static_cast<std::size_t>(c * rows + r)] : x[static_cast<std::size_t>(r * cols + c)];
}

// x rounded to bfloat16 (to nearest, ties to even) and back: what a bf16 operand holds.
float RoundedToBf16(float x) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  bits = (bits + 0x7FFFu + ((bits >> 16) & 1u)) & 0xFFFF0000u;
  float out = 0.0f;
  std::memcpy(&out, &bits, sizeof out);
  return out;
}

// With `bf16`, the definition is taken over the operands rounded to bf16: the
// kernel's products of bf16 numbers are exact in fp32 and summed in fp32.
void ExpectMatchesTheDefinition(std::int64_t m, std::int64_t n, std::int64_t k, bool transpose_a, bool transpose_b,
                                int threads = 1, bool bf16 = false) {
  std::mt19937 rng(static_cast<unsigned>(m * 31 + n * 7 + k));
  std::normal_distribution<float> normal;
  std::vector<float> a(static_cast<std::size_t>(m * k)), b(static_cast<std::size_t>(k * n));
  for (float& x : a) x = normal(rng);
  for (float& x : b) x = normal(rng);
  std::vector<float> c(static_cast<std::size_t>(m * n), std::nanf(""));
  OneDnnMatmul(a.data(), transpose_a, b.data(), transpose_b, c.data(), m, n, k, threads, bf16);
  if (bf16) {
    for (float& x : a) x = RoundedToBf16(x);
    for (float& x : b) x = RoundedToBf16(x);
  }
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

// bf16 needs a CPU where oneDNN has a bf16 matmul (AVX-512 here); elsewhere these skip
#define WINGMAN_SKIP_WITHOUT_BF16() \
  if (OneDnnMatmulKernel(/*bf16=*/true) == "unavailable") GTEST_SKIP() << "no bf16 matmul on this CPU"

TEST(OneDnnMatmul, Bf16IsTheProductOfTheOperandsRoundedToBf16) {
  WINGMAN_SKIP_WITHOUT_BF16();
  for (bool ta : {false, true})
    for (bool tb : {false, true}) ExpectMatchesTheDefinition(37, 19, 23, ta, tb, 1, /*bf16=*/true);
  ExpectMatchesTheDefinition(64, 512, 96, false, true, 1, true);  // a wide layer's forward
  ExpectMatchesTheDefinition(512, 96, 64, true, false, 2, true);  // its weight gradient, two threads
}

TEST(OneDnnMatmul, Bf16AndFp32PrimitivesOfOneShapeAreKeptApart) {
  WINGMAN_SKIP_WITHOUT_BF16();
  // the same shape in both precisions, in turn: each result is its own precision's
  ExpectMatchesTheDefinition(40, 30, 50, false, true);
  ExpectMatchesTheDefinition(40, 30, 50, false, true, 1, true);
  ExpectMatchesTheDefinition(40, 30, 50, false, true);
}

TEST(OneDnnMatmul, Bf16RoundsTheOperands) {
  WINGMAN_SKIP_WITHOUT_BF16();
  // 1 + 2^-10 is not a bf16 number (8 bits of mantissa): it rounds to 1
  const std::vector<float> a = {1.0f + 1.0f / 1024.0f}, b = {1.0f};
  float fp32 = 0.0f, bf16 = 0.0f;
  OneDnnMatmul(a.data(), false, b.data(), false, &fp32, 1, 1, 1, 1);
  OneDnnMatmul(a.data(), false, b.data(), false, &bf16, 1, 1, 1, 1, /*bf16=*/true);
  EXPECT_EQ(fp32, 1.0f + 1.0f / 1024.0f);
  EXPECT_EQ(bf16, 1.0f);
}

}  // namespace
}  // namespace wingman::rl
