#include "rl/panel_kernels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace wingman::rl {
namespace {

TEST(PanelKernels, PackPanelsPutsEachOutputsWeightsInItsPanelColumnAndPadsWithZeros) {
  const std::size_t in = 3, out = 70;  // a full panel and one of six outputs
  std::vector<float> weight(in * out), bias(out);
  for (std::size_t o = 0; o < out; ++o) {
    bias[o] = static_cast<float>(o);
    for (std::size_t i = 0; i < in; ++i) weight[o * in + i] = static_cast<float>(100 * o + i);
  }
  const PanelLayer l = PackPanels(weight, bias, in, out);
  ASSERT_EQ(l.panel_count(), 2u);
  ASSERT_EQ(l.panels.size(), 2 * in * kPanelWidth);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(l.panels.data()) % 64, 0u);
  EXPECT_EQ(l.panels[(0 * in + 2) * kPanelWidth + 5], 502.0f);              // output 5, input 2
  EXPECT_EQ(l.panels[(1 * in + 1) * kPanelWidth + 3], 100.0f * 67 + 1.0f);  // output 67, input 1
  EXPECT_EQ(l.panels[(1 * in + 0) * kPanelWidth + 6], 0.0f);                // past the last output
  EXPECT_EQ(l.bias[69], 69.0f);
  EXPECT_EQ(l.bias[70], 0.0f);
  EXPECT_THROW(PackPanels(weight, bias, in, out + 1), std::invalid_argument);
}

TEST(PanelKernels, EveryKernelComputesTheLayerAndWritesOnlyItsOutputs) {
  // y = relu(x Wᵀ + b) with W[o][i] = (o - i) / 8 and b[o] = -o / 4, exact in float;
  // 1 to 4 rows (each kernel's every path), the inputs strided wider than the layer
  const std::size_t in = 5, out = 70, x_stride = 7, y_stride = 80;
  std::vector<float> weight(in * out), bias(out);
  for (std::size_t o = 0; o < out; ++o) {
    bias[o] = -static_cast<float>(o) / 4;
    for (std::size_t i = 0; i < in; ++i) weight[o * in + i] = (static_cast<float>(o) - static_cast<float>(i)) / 8;
  }
  const PanelLayer l = PackPanels(weight, bias, in, out);
  std::vector<float> x(4 * x_stride);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = static_cast<float>(k % 4) - 1.0f;
  for (MlpKernel kernel : {MlpKernel::kPortable, MlpKernel::kAvx2, MlpKernel::kAvx512}) {
    if (!KernelSupported(kernel)) continue;
    for (std::size_t rows = 1; rows <= 4; ++rows)
      for (bool relu : {false, true}) {
        std::vector<float> y(4 * y_stride, -7.0f);
        ForwardPanels(kernel, l, x.data(), x_stride, rows, y.data(), y_stride, relu);
        for (std::size_t r = 0; r < 4; ++r)
          for (std::size_t o = 0; o < y_stride; ++o) {
            float want = -7.0f;  // untouched past the layer's outputs and its rows
            if (o < out && r < rows) {
              want = bias[o];
              for (std::size_t i = 0; i < in; ++i) want += weight[o * in + i] * x[r * x_stride + i];
              if (relu) want = std::max(want, 0.0f);
            }
            EXPECT_EQ(y[r * y_stride + o], want)
                << KernelName(kernel) << " rows " << rows << " row " << r << " output " << o;
          }
      }
  }
}

TEST(PanelKernels, ANotANumberComesThroughTheReluAsLibTorchsDoes) {
  const PanelLayer l = PackPanels(std::vector<float>{1.0f, 1.0f}, std::vector<float>{0.0f, -1.0f}, 1, 2);
  const float x[1] = {std::numeric_limits<float>::quiet_NaN()};
  for (MlpKernel kernel : {MlpKernel::kPortable, MlpKernel::kAvx2, MlpKernel::kAvx512}) {
    if (!KernelSupported(kernel)) continue;
    float y[2] = {0.0f, 0.0f};
    ForwardPanels(kernel, l, x, 1, 1, y, 2, /*relu=*/true);
    EXPECT_TRUE(std::isnan(y[0]) && std::isnan(y[1])) << KernelName(kernel);
  }
}

TEST(PanelKernels, RefusesRowCountsOutsideOneToFour) {
  const PanelLayer l = PackPanels(std::vector<float>{1.0f}, std::vector<float>{0.0f}, 1, 1);
  float x[5] = {}, y[5] = {};
  EXPECT_THROW(ForwardPanels(MlpKernel::kPortable, l, x, 1, 0, y, 1, false), std::invalid_argument);
  EXPECT_THROW(ForwardPanels(MlpKernel::kPortable, l, x, 1, 5, y, 1, false), std::invalid_argument);
}

}  // namespace
}  // namespace wingman::rl
