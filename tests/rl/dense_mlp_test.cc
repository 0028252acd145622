#include "rl/dense_mlp.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/rng.h"

namespace wingman::rl {
namespace {

// A random network inputs -> hidden... -> actions, as a weights file holds it.
Weights RandomWeights(std::int64_t inputs, std::vector<std::int64_t> hidden, std::int64_t actions, std::uint64_t seed) {
  Weights w;
  w.info = ModelInfo{"pursuit", hidden, inputs, actions};
  sim::Rng rng(seed);
  std::int64_t in = inputs;
  hidden.push_back(actions);
  for (std::int64_t out : hidden) {
    std::vector<float> weight(static_cast<std::size_t>(out * in)), bias(static_cast<std::size_t>(out));
    for (float& v : weight) v = static_cast<float>(rng.Uniform(-1, 1) / std::sqrt(static_cast<double>(in)));
    for (float& v : bias) v = static_cast<float>(rng.Uniform(-0.1, 0.1));
    w.tensors.push_back(weight);
    w.tensors.push_back(bias);
    in = out;
  }
  return w;
}

TEST(DenseMlp, ComputesAHandCheckedNetwork) {
  // 2 -> 2 (ReLU) -> 1: h = relu([1 -1; 2 0.5] x + [0; -1]), y = [3 -2] h + 0.5
  Weights w;
  w.info = ModelInfo{"pursuit", {2}, 2, 1};
  w.tensors = {{1.0f, -1.0f, 2.0f, 0.5f}, {0.0f, -1.0f}, {3.0f, -2.0f}, {0.5f}};
  for (bool portable : {false, true}) {
    DenseMlp net(w, portable);
    const std::vector<float> x = {2.0f, 1.0f, -1.0f, 1.0f};  // two rows
    std::vector<float> y(2);
    net.Forward(x, 2, y);
    // row 1: h = relu(1, 3.5) -> y = 3 - 7 + 0.5; row 2: h = relu(-2, -2.5) = 0 -> y = 0.5
    EXPECT_FLOAT_EQ(y[0], -3.5f);
    EXPECT_FLOAT_EQ(y[1], 0.5f);
  }
}

TEST(DenseMlp, VectorisedKernelsMatchThePortableOnesAtEveryBlockSize) {
  // odd widths exercise the tails of the eight-wide loop and the odd last row
  if (!DenseMlp::Vectorised()) GTEST_SKIP() << "no AVX2 + FMA on this CPU: only the portable kernels run";
  const Weights w = RandomWeights(13, {37, 64, 21}, 15, 3);
  DenseMlp fast(w), portable(w, true);
  sim::Rng rng(5);
  for (std::size_t rows : {1u, 2u, 3u, 4u, 5u, 9u}) {
    std::vector<float> x(rows * 13);
    for (float& v : x) v = static_cast<float>(rng.Uniform(-1, 1));
    std::vector<float> a(rows * 15), b(rows * 15);
    fast.Forward(x, rows, a);
    portable.Forward(x, rows, b);
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-5 * (1 + std::abs(b[k]))) << rows << " " << k;
    // each row's result does not depend on the rows beside it
    for (std::size_t r = 0; r < rows; ++r) {
      std::vector<float> one(15);
      fast.Forward(std::span<const float>(x).subspan(r * 13, 13), 1, one);
      for (int k = 0; k < 15; ++k) EXPECT_NEAR(one[k], a[r * 15 + k], 1e-6 * (1 + std::abs(one[k])));
    }
  }
}

}  // namespace
}  // namespace wingman::rl
