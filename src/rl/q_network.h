// The Q-network: an MLP from the 13-number observation to 15 action values.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "config/learner.h"

namespace wingman::rl {

/// Linear layers with ReLU between them; the paper preset is 13-512-1024-512-15.
class QNetworkImpl : public torch::nn::Module {
 public:
  QNetworkImpl(std::int64_t inputs, std::vector<std::int64_t> hidden, std::int64_t actions);
  torch::Tensor forward(torch::Tensor observations);
  const std::vector<std::int64_t>& hidden() const { return hidden_; }
  std::int64_t inputs() const { return inputs_; }
  std::int64_t actions() const { return actions_; }
  const std::vector<torch::nn::Linear>& layers() const { return layers_; }
  /// Multiply-accumulates of one forward pass for one observation.
  std::int64_t MacsPerSample() const;

 private:
  std::int64_t inputs_, actions_;
  std::vector<std::int64_t> hidden_;
  std::vector<torch::nn::Linear> layers_;
};
TORCH_MODULE(QNetwork);

/// Copies every parameter of `from` into `to` (same architecture), without autograd.
void CopyParameters(const QNetwork& from, QNetwork& to);

}  // namespace wingman::rl
