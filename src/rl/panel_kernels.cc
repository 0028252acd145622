#include "rl/panel_kernels.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <stdexcept>
#include <string>

#include "sim/rollout_kernels.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define WINGMAN_X86 1
#endif

namespace wingman::rl {

namespace {

constexpr std::size_t kW = kPanelWidth;

// The panel's sums for kRows rows, `count` (≤ kW) of them valid: + bias, ReLU, stored.
template <int kRows>
void Finish(const float (&sum)[kRows][kW], const float* bias, std::size_t count, float* y, std::size_t y_stride,
            bool relu) {
  for (int r = 0; r < kRows; ++r)
    for (std::size_t j = 0; j < count; ++j) {
      const float v = sum[r][j] + bias[j];
      y[r * y_stride + j] = relu ? std::max(v, 0.0f) : v;
    }
}

template <int kRows>
void PanelsPortable(const PanelLayer& l, const float* x, std::size_t x_stride, float* y, std::size_t y_stride,
                    bool relu) {
  for (std::size_t p = 0; p < l.panel_count(); ++p) {
    const float* w = l.panels.data() + p * l.in * kW;
    float sum[kRows][kW] = {};
    for (std::size_t i = 0; i < l.in; ++i)
      for (int r = 0; r < kRows; ++r) {
        const float xi = x[r * x_stride + i];
        for (std::size_t j = 0; j < kW; ++j) sum[r][j] += w[i * kW + j] * xi;
      }
    Finish<kRows>(sum, l.bias.data() + p * kW, std::min(kW, l.out - p * kW), y + p * kW, y_stride, relu);
  }
}

#ifdef WINGMAN_X86

// A slab of kVecs x 8 outputs of each panel at a time, kRows x kVecs accumulators
// (at most 8 of the 16 ymm registers).
template <int kRows>
__attribute__((target("avx2,fma"))) void PanelsAvx2(const PanelLayer& l, const float* x, std::size_t x_stride, float* y,
                                                    std::size_t y_stride, bool relu) {
  constexpr int kVecs = kRows == 1 ? 8 : kRows == 2 ? 4 : 2;
  constexpr std::size_t kSlab = 8 * kVecs;
  for (std::size_t p = 0; p < l.panel_count(); ++p) {
    const float* w = l.panels.data() + p * l.in * kW;
    alignas(32) float sum[kRows][kW];
    for (std::size_t s = 0; s < kW; s += kSlab) {
      __m256 acc[kRows][kVecs];
      for (int r = 0; r < kRows; ++r)
        for (int v = 0; v < kVecs; ++v) acc[r][v] = _mm256_setzero_ps();
      for (std::size_t i = 0; i < l.in; ++i) {
        const float* wi = w + i * kW + s;
        for (int r = 0; r < kRows; ++r) {
          const __m256 xi = _mm256_broadcast_ss(x + r * x_stride + i);
          for (int v = 0; v < kVecs; ++v) acc[r][v] = _mm256_fmadd_ps(_mm256_load_ps(wi + 8 * v), xi, acc[r][v]);
        }
      }
      for (int r = 0; r < kRows; ++r)
        for (int v = 0; v < kVecs; ++v) _mm256_store_ps(sum[r] + s + 8 * static_cast<std::size_t>(v), acc[r][v]);
    }
    Finish<kRows>(sum, l.bias.data() + p * kW, std::min(kW, l.out - p * kW), y + p * kW, y_stride, relu);
  }
}

// kPanels whole panels at a time (two at one row, so that eight accumulators hide
// the FMA latency): four zmm accumulators per row and panel.
template <int kRows, int kPanels = (kRows == 1 ? 2 : 1)>
__attribute__((target("avx512f"))) void PanelsAvx512(const PanelLayer& l, const float* x, std::size_t x_stride,
                                                     float* y, std::size_t y_stride, bool relu) {
  const __m512 zero = _mm512_setzero_ps();
  const std::size_t panels = l.panel_count();
  for (std::size_t p0 = 0; p0 < panels; p0 += kPanels) {
    const int here = static_cast<int>(std::min<std::size_t>(kPanels, panels - p0));
    __m512 acc[kPanels][kRows][4];
    for (int q = 0; q < kPanels; ++q)
      for (int r = 0; r < kRows; ++r)
        for (int v = 0; v < 4; ++v) acc[q][r][v] = zero;
    const float* w = l.panels.data() + p0 * l.in * kW;
    if (here == kPanels) {
      for (std::size_t i = 0; i < l.in; ++i)
        for (int q = 0; q < kPanels; ++q) {
          const float* wi = w + (q * l.in + i) * kW;
          const __m512 w0 = _mm512_load_ps(wi), w1 = _mm512_load_ps(wi + 16), w2 = _mm512_load_ps(wi + 32),
                       w3 = _mm512_load_ps(wi + 48);
          for (int r = 0; r < kRows; ++r) {
            const __m512 xi = _mm512_set1_ps(x[r * x_stride + i]);
            acc[q][r][0] = _mm512_fmadd_ps(w0, xi, acc[q][r][0]);
            acc[q][r][1] = _mm512_fmadd_ps(w1, xi, acc[q][r][1]);
            acc[q][r][2] = _mm512_fmadd_ps(w2, xi, acc[q][r][2]);
            acc[q][r][3] = _mm512_fmadd_ps(w3, xi, acc[q][r][3]);
          }
        }
    } else {  // the one panel left over
      for (std::size_t i = 0; i < l.in; ++i) {
        const float* wi = w + i * kW;
        for (int r = 0; r < kRows; ++r) {
          const __m512 xi = _mm512_set1_ps(x[r * x_stride + i]);
          for (int v = 0; v < 4; ++v) acc[0][r][v] = _mm512_fmadd_ps(_mm512_load_ps(wi + 16 * v), xi, acc[0][r][v]);
        }
      }
    }
    for (int q = 0; q < here; ++q) {
      const std::size_t p = p0 + static_cast<std::size_t>(q);
      const float* bias = l.bias.data() + p * kW;
      const std::size_t count = std::min(kW, l.out - p * kW);
      for (int r = 0; r < kRows; ++r) {
        float* yr = y + r * y_stride + p * kW;
        for (int v = 0; v < 4; ++v) {
          const std::size_t first = 16 * static_cast<std::size_t>(v);
          if (first >= count) break;
          __m512 out = _mm512_add_ps(acc[q][r][v], _mm512_load_ps(bias + first));
          // max(0, v) returns v when v is NaN, as std::max(v, 0.0f) and LibTorch's ReLU
          // do (maskz_: max_ps trips GCC 12's uninitialised warning)
          if (relu) out = _mm512_maskz_max_ps(static_cast<__mmask16>(0xffff), zero, out);
          const auto n = static_cast<unsigned>(std::min<std::size_t>(16, count - first));
          _mm512_mask_storeu_ps(yr + first, static_cast<__mmask16>((1u << n) - 1u), out);
        }
      }
    }
  }
}

#endif

using PanelFn = void (*)(const PanelLayer&, const float*, std::size_t, float*, std::size_t, bool);

std::array<PanelFn, 4> Table(MlpKernel kernel) {
  switch (kernel) {
#ifdef WINGMAN_X86
    case MlpKernel::kAvx2:
      return {PanelsAvx2<1>, PanelsAvx2<2>, PanelsAvx2<3>, PanelsAvx2<4>};
    case MlpKernel::kAvx512:
      return {PanelsAvx512<1>, PanelsAvx512<2>, PanelsAvx512<3>, PanelsAvx512<4>};
#endif
    default:
      return {PanelsPortable<1>, PanelsPortable<2>, PanelsPortable<3>, PanelsPortable<4>};
  }
}

}  // namespace

bool KernelSupported(MlpKernel kernel) {
  switch (kernel) {
    case MlpKernel::kBest:
    case MlpKernel::kPortable:
      return true;
#ifdef WINGMAN_X86
    // the CPU's instruction sets, asked where the simulator's kernels ask them
    case MlpKernel::kAvx2:
      return sim::SimdKernelSupported(sim::SimdKernel::kAvx2);
    case MlpKernel::kAvx512:
      return sim::SimdKernelSupported(sim::SimdKernel::kAvx512);
#endif
    default:
      return false;
  }
}

MlpKernel ResolveKernel(MlpKernel kernel) {
  if (kernel != MlpKernel::kBest) return kernel;
  for (MlpKernel k : {MlpKernel::kAvx512, MlpKernel::kAvx2})
    if (KernelSupported(k)) return k;
  return MlpKernel::kPortable;
}

std::string_view KernelName(MlpKernel kernel) {
  switch (kernel) {
    case MlpKernel::kBest:
      return "best";
    case MlpKernel::kPortable:
      return "portable";
    case MlpKernel::kAvx2:
      return "avx2";
    case MlpKernel::kAvx512:
      return "avx512";
  }
  return "?";
}

PanelLayer PackPanels(std::span<const float> weight, std::span<const float> bias, std::size_t in, std::size_t out) {
  if (weight.size() != in * out || bias.size() != out)
    throw std::invalid_argument("PackPanels: weight must be out x in and bias out long");
  PanelLayer l;
  l.in = in;
  l.out = out;
  l.panels.assign(l.panel_count() * in * kW, 0.0f);
  l.bias.assign(l.panel_count() * kW, 0.0f);
  for (std::size_t o = 0; o < out; ++o) {
    const std::size_t p = o / kW, j = o % kW;
    for (std::size_t i = 0; i < in; ++i) l.panels[(p * in + i) * kW + j] = weight[o * in + i];
    l.bias[o] = bias[o];
  }
  return l;
}

void ForwardPanels(MlpKernel kernel, const PanelLayer& layer, const float* x, std::size_t x_stride, std::size_t rows,
                   float* y, std::size_t y_stride, bool relu) {
  if (rows < 1 || rows > 4) throw std::invalid_argument("ForwardPanels: 1 to 4 rows at a time");
  if (!KernelSupported(kernel))
    throw std::invalid_argument("ForwardPanels: this CPU does not run the " + std::string(KernelName(kernel)) +
                                " kernel");
  assert(layer.panels.size() == layer.panel_count() * layer.in * kW && layer.bias.size() == layer.panel_count() * kW);
  Table(ResolveKernel(kernel))[rows - 1](layer, x, x_stride, y, y_stride, relu);
}

}  // namespace wingman::rl
