// The learner's passes through the Q-network without autograd: every activation
// in a buffer that lives from one update to the next, ReLU in place, and the
// backward pass written out layer by layer (dW = dYᵀ X, db = Σ dY, dX = dY W,
// masked where the ReLU was off). Autograd would allocate each 1024 x 1024
// activation and gradient afresh, copy them for out-of-place ReLUs and record a
// graph for the two no-gradient passes over s'; at the paper's batch that was a
// quarter of an update beside the GEMMs themselves (docs/MODEL.md §15).
#pragma once

#include <cstdint>
#include <vector>

#include <torch/torch.h>

#include "config/learner.h"
#include "rl/q_network.h"

namespace wingman::rl {

class MlpPass {
 public:
  /// `gemm`: where the wide layers' products run (learner.gemm); `precision`: their
  /// operands (learner.precision; bf16 runs on oneDNN only).
  explicit MlpPass(config::Gemm gemm = config::Gemm::kOneDnn, config::Precision precision = config::Precision::kFp32)
      : gemm_(gemm), bf16_(precision == config::Precision::kBf16) {}

  /// The Q-values of `observations` (rows x inputs) through `net`, no gradient.
  /// The result lives in buffer `slot` (0 or 1) until the next call with that slot.
  const torch::Tensor& Evaluate(QNetworkImpl& net, const torch::Tensor& observations, int slot);

  /// The Q-values of `observations` through `net`, keeping what Backward needs.
  const torch::Tensor& Forward(QNetworkImpl& net, const torch::Tensor& observations);

  /// With dL/dQ for the last Forward (rows x actions), sets every parameter's
  /// gradient of `net` (the same network) to dL/dparameter, replacing what it held.
  void Backward(QNetworkImpl& net, const torch::Tensor& grad_q);

 private:
  config::Gemm gemm_;
  bool bf16_;
  torch::Tensor input_;                     // the last Forward's observations
  std::vector<torch::Tensor> activations_;  // each layer's output, ReLU applied (not on the last)
  std::vector<torch::Tensor> scratch_[2];   // Evaluate's, per slot
  std::vector<torch::Tensor> deltas_;       // dL/d(layer i's input), per layer

  void RunLayers(QNetworkImpl& net, const torch::Tensor& observations, std::vector<torch::Tensor>& outputs);
};

}  // namespace wingman::rl
