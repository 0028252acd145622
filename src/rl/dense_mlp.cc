#include "rl/dense_mlp.h"

#include <algorithm>
#include <cassert>
#include <stdexcept>
#include <string>

namespace wingman::rl {

DenseMlp::DenseMlp(const Weights& weights, MlpKernel kernel) : kernel_(ResolveKernel(kernel)) {
  if (!KernelSupported(kernel_))
    throw std::invalid_argument("DenseMlp: this CPU does not run the " + std::string(KernelName(kernel_)) + " kernel");
  std::size_t in = static_cast<std::size_t>(weights.info.inputs);
  const std::size_t n = weights.info.hidden.size() + 1;
  assert(weights.tensors.size() == 2 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t out = static_cast<std::size_t>(k + 1 < n ? weights.info.hidden[k] : weights.info.actions);
    layers_.push_back(PackPanels(weights.tensors[2 * k], weights.tensors[2 * k + 1], in, out));
    widest_ = std::max(widest_, out);
    in = out;
  }
}

void DenseMlp::Forward(std::span<const float> in, std::size_t rows, std::span<float> out) const {
  assert(in.size() >= rows * inputs() && out.size() >= rows * outputs());
  const std::size_t widest = widest_;
  thread_local std::vector<float> scratch;  // activations between layers, four rows at a time, two buffers
  if (scratch.size() < 8 * widest) scratch.resize(8 * widest);
  float* buffers[2] = {scratch.data(), scratch.data() + 4 * widest};
  for (std::size_t first = 0; first < rows; first += 4) {
    const std::size_t block = std::min<std::size_t>(4, rows - first);
    const float* x = in.data() + first * inputs();
    std::size_t x_stride = inputs();
    for (std::size_t k = 0; k < layers_.size(); ++k) {
      const bool last = k + 1 == layers_.size();
      float* y = last ? out.data() + first * outputs() : buffers[k % 2];
      const std::size_t y_stride = last ? outputs() : widest;
      ForwardPanels(kernel_, layers_[k], x, x_stride, block, y, y_stride, !last);
      x = y;
      x_stride = y_stride;
    }
  }
}

void GreedyActions(const DenseMlp& network, std::span<const float> in, std::size_t rows, std::vector<float>& q,
                   std::vector<int>& actions) {
  const std::size_t width = network.outputs();
  q.resize(rows * width);
  actions.resize(rows);
  if (rows == 0) return;
  network.Forward(in, rows, q);
  for (std::size_t k = 0; k < rows; ++k) {
    const float* row = q.data() + k * width;
    actions[k] = static_cast<int>(std::max_element(row, row + width) - row);
  }
}

}  // namespace wingman::rl
