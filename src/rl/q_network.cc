#include "rl/q_network.h"

namespace wingman::rl {

QNetworkImpl::QNetworkImpl(std::int64_t inputs, std::vector<std::int64_t> hidden, std::int64_t actions)
    : inputs_(inputs), actions_(actions), hidden_(std::move(hidden)) {
  std::int64_t width = inputs_;
  for (std::size_t i = 0; i <= hidden_.size(); ++i) {
    const std::int64_t out = i < hidden_.size() ? hidden_[i] : actions_;
    layers_.push_back(register_module("fc" + std::to_string(i), torch::nn::Linear(width, out)));
    width = out;
  }
}

torch::Tensor QNetworkImpl::forward(torch::Tensor x) {
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    x = layers_[i]->forward(x);
    if (i + 1 < layers_.size()) x = torch::relu(x);
  }
  return x;
}

std::int64_t QNetworkImpl::MacsPerSample() const {
  std::int64_t macs = 0, width = inputs_;
  for (std::size_t i = 0; i <= hidden_.size(); ++i) {
    const std::int64_t out = i < hidden_.size() ? hidden_[i] : actions_;
    macs += width * out;
    width = out;
  }
  return macs;
}

void CopyParameters(const QNetwork& from, QNetwork& to) {
  torch::NoGradGuard no_grad;
  const auto source = from->parameters();
  auto target = to->parameters();
  for (std::size_t i = 0; i < source.size(); ++i) target[i].copy_(source[i]);
}

}  // namespace wingman::rl
