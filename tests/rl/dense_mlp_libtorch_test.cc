// rl::DenseMlp against LibTorch's forward pass of the same weights: the shipped
// pursuit model and a random paper-sized network.
#include <gtest/gtest.h>

#include <cmath>

#include <torch/torch.h>

#include "rl/dense_mlp.h"
#include "rl/model_io.h"
#include "sim/actions.h"
#include "sim/observation.h"
#include "sim/rng.h"

namespace wingman::rl {
namespace {

void ExpectSameAsLibTorch(QNetwork net, const Weights& w, int rows, MlpKernel kernel) {
  SCOPED_TRACE(std::string(KernelName(kernel)));
  torch::NoGradGuard no_grad;
  DenseMlp dense(w, kernel);
  sim::Rng rng(17);
  std::vector<float> x(static_cast<std::size_t>(rows) * sim::kObservationSize);
  for (float& v : x) v = static_cast<float>(rng.Uniform(-1.2, 1.2));
  std::vector<float> q(static_cast<std::size_t>(rows) * sim::kActionCount);
  dense.Forward(x, static_cast<std::size_t>(rows), q);
  const torch::Tensor expected = net->forward(torch::from_blob(x.data(), {rows, sim::kObservationSize})).contiguous();
  const float* e = expected.data_ptr<float>();
  int same_argmax = 0;
  for (int r = 0; r < rows; ++r) {
    for (int k = 0; k < sim::kActionCount; ++k) {
      const float want = e[r * sim::kActionCount + k];
      ASSERT_NEAR(q[r * sim::kActionCount + k], want, 1e-4 * (1 + std::abs(want))) << "row " << r << " action " << k;
    }
    const auto best = [](const float* row) { return std::max_element(row, row + sim::kActionCount) - row; };
    same_argmax += best(q.data() + r * sim::kActionCount) == best(e + r * sim::kActionCount) ? 1 : 0;
  }
  EXPECT_EQ(same_argmax, rows);  // the greedy action too
}

TEST(DenseMlpLibTorch, ShippedPursuitModelGivesLibTorchsQValues) {
  const std::filesystem::path file = std::filesystem::path(WINGMAN_SOURCE_DIR) / "models" / "pursuit.pt";
  ModelInfo info;
  const QNetwork net = LoadModel(file, &info);
  const Weights w = LoadWeights(file, sim::kObservationSize, sim::kActionCount);
  for (MlpKernel kernel : {MlpKernel::kPortable, MlpKernel::kAvx2, MlpKernel::kAvx512})
    if (KernelSupported(kernel)) ExpectSameAsLibTorch(net, w, 500, kernel);
}

TEST(DenseMlpLibTorch, RandomPaperNetworkGivesLibTorchsQValues) {
  torch::manual_seed(9);
  const QNetwork net(sim::kObservationSize, std::vector<std::int64_t>{512, 1024, 512}, sim::kActionCount);
  const Weights w = WeightsOf(net, "bait");
  for (MlpKernel kernel : {MlpKernel::kPortable, MlpKernel::kAvx2, MlpKernel::kAvx512})
    if (KernelSupported(kernel))
      for (int rows : {1, 3, 8}) ExpectSameAsLibTorch(net, w, rows, kernel);
}

}  // namespace
}  // namespace wingman::rl
