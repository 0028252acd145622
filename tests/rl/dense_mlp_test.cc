#include "rl/dense_mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "sim/rng.h"

namespace wingman::rl {
namespace {

std::vector<MlpKernel> SupportedKernels() {
  std::vector<MlpKernel> kernels;
  for (MlpKernel k : {MlpKernel::kPortable, MlpKernel::kAvx2, MlpKernel::kAvx512})
    if (KernelSupported(k)) kernels.push_back(k);
  return kernels;
}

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
  for (MlpKernel kernel : SupportedKernels()) {
    DenseMlp net(w, kernel);
    const std::vector<float> x = {2.0f, 1.0f, -1.0f, 1.0f};  // two rows
    std::vector<float> y(2);
    net.Forward(x, 2, y);
    // row 1: h = relu(1, 3.5) -> y = 3 - 7 + 0.5; row 2: h = relu(-2, -2.5) = 0 -> y = 0.5
    EXPECT_FLOAT_EQ(y[0], -3.5f) << KernelName(kernel);
    EXPECT_FLOAT_EQ(y[1], 0.5f) << KernelName(kernel);
  }
}

TEST(DenseMlp, VectorisedKernelsMatchThePortableOnesAtEveryBlockSize) {
  // widths off the 64-output panel and the 8- and 16-wide vectors exercise the
  // masked tails; 70 outputs make a second, nearly empty panel
  const Weights w = RandomWeights(13, {37, 70, 21}, 15, 3);
  const DenseMlp portable(w, MlpKernel::kPortable);
  sim::Rng rng(5);
  for (MlpKernel kernel : SupportedKernels()) {
    const DenseMlp fast(w, kernel);
    for (std::size_t rows : {1u, 2u, 3u, 4u, 5u, 9u}) {
      std::vector<float> x(rows * 13);
      for (float& v : x) v = static_cast<float>(rng.Uniform(-1, 1));
      std::vector<float> a(rows * 15), b(rows * 15);
      fast.Forward(x, rows, a);
      portable.Forward(x, rows, b);
      for (std::size_t k = 0; k < a.size(); ++k)
        EXPECT_NEAR(a[k], b[k], 1e-5 * (1 + std::abs(b[k]))) << KernelName(kernel) << " " << rows << " " << k;
      // each row's result does not depend on the rows beside it
      for (std::size_t r = 0; r < rows; ++r) {
        std::vector<float> one(15);
        fast.Forward(std::span<const float>(x).subspan(r * 13, 13), 1, one);
        for (int k = 0; k < 15; ++k) EXPECT_EQ(one[k], a[r * 15 + k]) << KernelName(kernel) << " " << rows;
      }
    }
  }
}

TEST(DenseMlp, Avx2AndAvx512GiveTheSameBits) {
  // both sum each output's products input after input with fused multiply-adds,
  // so a model flies the same on every x86 CPU with AVX2 + FMA
  if (!KernelSupported(MlpKernel::kAvx2) || !KernelSupported(MlpKernel::kAvx512))
    GTEST_SKIP() << "this CPU does not run both vector kernels";
  const Weights w = RandomWeights(13, {512, 1024, 512}, 15, 11);
  const DenseMlp avx2(w, MlpKernel::kAvx2), avx512(w, MlpKernel::kAvx512);
  sim::Rng rng(4);
  for (std::size_t rows : {1u, 2u, 3u, 4u, 7u}) {
    std::vector<float> x(rows * 13);
    for (float& v : x) v = static_cast<float>(rng.Uniform(-1.5, 1.5));
    std::vector<float> a(rows * 15), b(rows * 15);
    avx2.Forward(x, rows, a);
    avx512.Forward(x, rows, b);
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k], b[k]) << rows << " " << k;
  }
}

TEST(DenseMlp, FliesTheKernelItWasGivenAndAVectorOneByDefault) {
  const Weights w = RandomWeights(3, {4}, 2, 1);
  for (MlpKernel kernel : SupportedKernels()) EXPECT_EQ(DenseMlp(w, kernel).kernel(), kernel);
  const MlpKernel best = DenseMlp(w).kernel();
  EXPECT_TRUE(KernelSupported(best));
  if (KernelSupported(MlpKernel::kAvx2)) {
    EXPECT_NE(best, MlpKernel::kPortable);  // the vector kernels exist to be used
  }
  for (MlpKernel kernel : {MlpKernel::kAvx2, MlpKernel::kAvx512}) {
    if (!KernelSupported(kernel)) {
      EXPECT_THROW(DenseMlp(w, kernel), std::invalid_argument);
    }
  }
}

}  // namespace
}  // namespace wingman::rl
