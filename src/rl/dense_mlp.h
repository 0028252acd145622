// The Q-network's forward pass without LibTorch, for the small batches policies
// decide with (one UAV to a team's few): a float32 ReLU MLP over a weights file's
// tensors packed as output panels, each layer one pass over its weights for up to
// four inputs at a time (rl/panel_kernels.h: AVX-512 or AVX2 + FMA when the CPU
// has them, checked at run time; portable C++ otherwise). At batch 1 LibTorch pays
// for a general matrix product; this is bound by reading the weights once.
// Matches LibTorch's output to float rounding (tested).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "rl/panel_kernels.h"
#include "rl/weights_file.h"

namespace wingman::rl {

class DenseMlp {
 public:
  /// The network `weights` describes (DecodeWeights checked its sizes), flown
  /// with `kernel` (a named one for comparisons; std::invalid_argument when this
  /// CPU does not run it).
  explicit DenseMlp(const Weights& weights, MlpKernel kernel = MlpKernel::kBest);

  std::size_t inputs() const { return layers_.front().in; }
  std::size_t outputs() const { return layers_.back().out; }
  MlpKernel kernel() const { return kernel_; }

  /// The outputs of `rows` inputs (row-major, rows x inputs()) into `out`
  /// (rows x outputs()). Thread-safe: the activations live on the calling
  /// thread's own scratch.
  void Forward(std::span<const float> in, std::size_t rows, std::span<float> out) const;

 private:
  std::vector<PanelLayer> layers_;
  MlpKernel kernel_;
  std::size_t widest_ = 0;  // the widest layer's outputs
};

/// The greedy action of each of `rows` inputs (the first of equal Q-values, as
/// LibTorch's argmax), the Q-values left in `q` (resized to rows x outputs()).
void GreedyActions(const DenseMlp& network, std::span<const float> in, std::size_t rows, std::vector<float>& q,
                   std::vector<int>& actions);

}  // namespace wingman::rl
