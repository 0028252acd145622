// Kernels for one layer of a ReLU MLP over a few input rows (a policy's batch of
// one UAV to a team's few), with the weights packed as output panels: for each
// block of kPanelWidth outputs, input after input, that block's weights of the
// input, so a pass reads the layer's weights once, front to back, and each
// output keeps its own accumulator (no horizontal sums). At one row the pass is
// bound by how fast one core reads the weights (bench BM_PolicyForward beside
// BM_StreamPaperWeights). Each cache line of weights is read once per pass: the
// AVX-512 kernel walks whole panels (two at a time at one row), the AVX2 kernel
// strips of 64, 32 or 16 outputs of each panel by the number of rows.
#pragma once

#include <cstddef>
#include <new>
#include <span>
#include <string_view>
#include <vector>

namespace wingman::rl {

/// Outputs per panel: four AVX-512 registers, eight AVX2 ones.
inline constexpr std::size_t kPanelWidth = 64;

enum class MlpKernel {
  kBest,      // the fastest this CPU runs
  kPortable,  // plain C++
  kAvx2,      // AVX2 + FMA
  kAvx512,    // AVX-512F
};

/// Whether this CPU runs `kernel` (kBest and kPortable always).
bool KernelSupported(MlpKernel kernel);
/// `kernel`, with kBest replaced by the fastest supported one.
MlpKernel ResolveKernel(MlpKernel kernel);
std::string_view KernelName(MlpKernel kernel);

/// Storage aligned to a cache line (the kernels' loads then never split one).
template <typename T>
struct CacheLineAllocator {
  using value_type = T;
  CacheLineAllocator() = default;
  template <typename U>
  CacheLineAllocator(const CacheLineAllocator<U>&) {}  // NOLINT: rebinding is implicit by design
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{64})); }
  void deallocate(T* p, std::size_t) { ::operator delete (p, std::align_val_t{64}); }
  friend bool operator==(const CacheLineAllocator&, const CacheLineAllocator&) { return true; }
};
using AlignedFloats = std::vector<float, CacheLineAllocator<float>>;

/// A layer's weights packed as panels (see above) and its bias, both padded with
/// zeros to whole panels.
struct PanelLayer {
  std::size_t in = 0, out = 0;
  AlignedFloats panels;  // panel_count() x in x kPanelWidth
  AlignedFloats bias;    // panel_count() x kPanelWidth
  std::size_t panel_count() const { return (out + kPanelWidth - 1) / kPanelWidth; }
};

/// Packs `weight` (out x in, row-major, as LibTorch's Linear holds it) and `bias` (out).
PanelLayer PackPanels(std::span<const float> weight, std::span<const float> bias, std::size_t in, std::size_t out);

/// y = x Wᵀ + bias for 1 ≤ `rows` ≤ 4 inputs (row r at x + r·x_stride, its outputs at
/// y + r·y_stride), then ReLU when `relu`. Writes only the layer's `out` outputs.
/// Each output is the products summed input after input, then its bias, in every
/// kernel (the vector ones fuse each multiply-add), so they agree to float
/// rounding (AVX2 and AVX-512 to the bit) and a row's outputs do not depend on
/// the rows beside it. std::invalid_argument for other row counts or a kernel
/// this CPU does not run.
void ForwardPanels(MlpKernel kernel, const PanelLayer& layer, const float* x, std::size_t x_stride, std::size_t rows,
                   float* y, std::size_t y_stride, bool relu);

}  // namespace wingman::rl
