#include "rl/mlp_pass.h"

#include <gtest/gtest.h>

#include "sim/actions.h"
#include "sim/observation.h"

namespace wingman::rl {
namespace {

// The gradient autograd gives for L = Σ Q ⊙ dQ (so dL/dQ = dQ), parameter by parameter.
std::vector<torch::Tensor> AutogradGradients(QNetwork& net, const torch::Tensor& x, const torch::Tensor& grad_q) {
  for (auto& p : net->parameters()) p.mutable_grad() = torch::Tensor();
  (net->forward(x) * grad_q).sum().backward();
  std::vector<torch::Tensor> grads;
  for (auto& p : net->parameters()) grads.push_back(p.grad().clone());
  return grads;
}

void ExpectPassMatchesAutograd(const std::vector<std::int64_t>& hidden, std::int64_t rows) {
  torch::manual_seed(7);
  QNetwork net(sim::kObservationSize, hidden, sim::kActionCount);
  const torch::Tensor x = torch::randn({rows, sim::kObservationSize});
  const torch::Tensor grad_q = torch::randn({rows, sim::kActionCount});
  const std::vector<torch::Tensor> expected = AutogradGradients(net, x, grad_q);

  MlpPass pass;
  torch::Tensor q;
  {
    torch::NoGradGuard no_grad;
    q = net->forward(x);
  }
  // twice: the second update runs on the kept buffers and must not see the first's
  for (int round = 0; round < 2; ++round) {
    for (auto& p : net->parameters()) p.mutable_grad() = torch::full_like(p, 1e6);
    EXPECT_TRUE(torch::allclose(pass.Forward(*net, x), q, 1e-5, 1e-6));
    pass.Backward(*net, grad_q);
    const auto params = net->parameters();
    for (std::size_t i = 0; i < params.size(); ++i) {
      const torch::Tensor& got = params[i].grad();
      const double scale = expected[i].abs().max().item<double>();
      EXPECT_LE((got - expected[i]).abs().max().item<double>(), 1e-5 * scale + 1e-7)
          << "parameter " << i << " of " << params.size() << ", round " << round;
    }
  }
  EXPECT_TRUE(torch::allclose(pass.Evaluate(*net, x, 1), q, 1e-5, 1e-6));
  // another batch size: the buffers are made again, the gradients still autograd's
  const torch::Tensor x2 = torch::randn({rows + 3, sim::kObservationSize});
  const torch::Tensor g2 = torch::randn({rows + 3, sim::kActionCount});
  const std::vector<torch::Tensor> expected2 = AutogradGradients(net, x2, g2);
  pass.Forward(*net, x2);
  pass.Backward(*net, g2);
  const auto params = net->parameters();
  for (std::size_t i = 0; i < params.size(); ++i) {
    const double scale = expected2[i].abs().max().item<double>();
    EXPECT_LE((params[i].grad() - expected2[i]).abs().max().item<double>(), 1e-5 * scale + 1e-7)
        << "resized, parameter " << i;
  }
}

TEST(MlpPass, GradientsAreAutogradsSmallNetwork) { ExpectPassMatchesAutograd({16, 32, 16}, 9); }

TEST(MlpPass, GradientsAreAutogradsOneHiddenLayer) { ExpectPassMatchesAutograd({24}, 5); }

TEST(MlpPass, GradientsAreAutogradsWideLayers) { ExpectPassMatchesAutograd({48, 80}, 11); }

TEST(MlpPass, ANonContiguousBatchIsReadAsItsRows) {
  torch::manual_seed(9);
  QNetwork net(sim::kObservationSize, std::vector<std::int64_t>{16}, sim::kActionCount);
  const torch::Tensor wide = torch::randn({6, 2 * sim::kObservationSize});
  const torch::Tensor x = wide.narrow(1, 0, sim::kObservationSize);  // every other stride
  ASSERT_FALSE(x.is_contiguous());
  torch::NoGradGuard no_grad;
  MlpPass pass;
  EXPECT_TRUE(torch::allclose(pass.Evaluate(*net, x, 0), net->forward(x.contiguous()), 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(pass.Forward(*net, x), net->forward(x.contiguous()), 1e-5, 1e-6));
}

TEST(MlpPass, GradientsAreAutogradsPaperNetworkAtABatch) { ExpectPassMatchesAutograd({512, 1024, 512}, 64); }

TEST(MlpPass, SomeUnitsAreOffSoTheMaskIsExercised) {
  // the tests above would pass without the ReLU mask only if no unit were off
  torch::manual_seed(7);
  QNetwork net(sim::kObservationSize, std::vector<std::int64_t>{16, 32, 16}, sim::kActionCount);
  const torch::Tensor x = torch::randn({9, sim::kObservationSize});
  torch::NoGradGuard no_grad;
  torch::nn::Linear first = net->layers()[0];
  const torch::Tensor pre = first->forward(x);
  EXPECT_GT((pre <= 0).sum().item<std::int64_t>(), 0);
  EXPECT_GT((pre > 0).sum().item<std::int64_t>(), 0);
}

TEST(MlpPass, EvaluateSlotsAreIndependent) {
  torch::manual_seed(3);
  QNetwork a(sim::kObservationSize, std::vector<std::int64_t>{8}, sim::kActionCount);
  QNetwork b(sim::kObservationSize, std::vector<std::int64_t>{8}, sim::kActionCount);
  const torch::Tensor x = torch::randn({4, sim::kObservationSize});
  MlpPass pass;
  const torch::Tensor& qa = pass.Evaluate(*a, x, 0);
  const torch::Tensor qa_copy = qa.clone();
  pass.Evaluate(*b, x, 1);
  EXPECT_TRUE(torch::equal(qa, qa_copy));
}

}  // namespace
}  // namespace wingman::rl
