#include "rl/mlp_pass.h"

#include <gtest/gtest.h>

#include "rl/onednn_matmul.h"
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

namespace wingman::rl {
namespace {

// The bf16 pass by its definition, in double: every wide layer's product (the
// 15-wide action layer's forward runs the fp32 DenseLayer) of operands rounded to
// bf16, forward and backward, ReLU masks from that forward. Q, then the gradients.
std::vector<torch::Tensor> Bf16Reference(QNetwork& net, const torch::Tensor& x, const torch::Tensor& grad_q) {
  auto round = [](const torch::Tensor& t) { return t.to(torch::kBFloat16).to(torch::kFloat64); };
  const auto& layers = net->layers();
  std::vector<torch::Tensor> acts{x.to(torch::kFloat64)};
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const torch::Tensor w = layers[i]->weight.detach().to(torch::kFloat64);
    const torch::Tensor b = layers[i]->bias.detach().to(torch::kFloat64);
    const bool wide = w.size(0) > 32;
    torch::Tensor h = (wide ? round(acts.back()).mm(round(w).t()) : acts.back().mm(w.t())) + b;
    acts.push_back(i + 1 < layers.size() ? h.relu() : h);
  }
  std::vector<torch::Tensor> out{acts.back()}, grads(2 * layers.size());
  torch::Tensor delta = grad_q.to(torch::kFloat64);
  for (std::size_t i = layers.size(); i-- > 0;) {
    grads[2 * i] = round(delta).t().mm(round(acts[i]));
    grads[2 * i + 1] = delta.sum(0);
    if (i == 0) break;
    delta = round(delta).mm(round(layers[i]->weight.detach().to(torch::kFloat64))) * (acts[i] > 0);
  }
  out.insert(out.end(), grads.begin(), grads.end());
  return out;
}

double RelativeError(const torch::Tensor& got, const torch::Tensor& expected) {
  return (got.to(torch::kFloat64) - expected).norm().item<double>() / expected.norm().item<double>();
}

TEST(MlpPass, Bf16IsThePassOfBf16Operands) {
  if (OneDnnMatmulKernel(/*bf16=*/true) == "unavailable") GTEST_SKIP() << "no bf16 matmul on this CPU";
  torch::manual_seed(5);
  QNetwork net(sim::kObservationSize, std::vector<std::int64_t>{512, 1024, 512}, sim::kActionCount);
  const torch::Tensor x = torch::randn({48, sim::kObservationSize});
  const torch::Tensor grad_q = torch::randn({48, sim::kActionCount});
  const std::vector<torch::Tensor> fp32 = AutogradGradients(net, x, grad_q);
  const std::vector<torch::Tensor> expected = Bf16Reference(net, x, grad_q);
  MlpPass pass(config::Gemm::kOneDnn, config::Precision::kBf16);
  EXPECT_LT(RelativeError(pass.Forward(*net, x), expected[0]), 1e-4);
  pass.Backward(*net, grad_q);
  const auto params = net->parameters();
  for (std::size_t i = 0; i < params.size(); ++i) {
    // fp32 accumulation against double (an activation on a rounding boundary may
    // round to the next bf16 number): an order below bf16 against fp32
    EXPECT_LT(RelativeError(params[i].grad(), expected[i + 1]), 1e-3) << "parameter " << i;
  }
  // and bf16 it is: the first layer's gradient is not fp32's (its ReLU masks
  // differ where a unit sits near zero, and every product rounds)
  EXPECT_GT(RelativeError(params[0].grad(), fp32[0].to(torch::kFloat64)), 1e-2);
}

}  // namespace
}  // namespace wingman::rl
