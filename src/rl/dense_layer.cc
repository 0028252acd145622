#include "rl/dense_layer.h"

#include <algorithm>

#include "rl/panel_kernels.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define WINGMAN_X86 1
#endif

namespace wingman::rl {

namespace {

// y[r][o] = bias[o] + sum_i W[o][i] x[r][i] for rows r < kRows, then ReLU when `relu`.
template <int kRows>
void LayerPortable(const float* w, const float* bias, std::size_t in, std::size_t out, const float* x, float* y,
                   std::size_t x_stride, std::size_t y_stride, bool relu) {
  for (std::size_t o = 0; o < out; ++o) {
    const float* row = w + o * in;
    for (int r = 0; r < kRows; ++r) {
      float sum = 0.0f;
      for (std::size_t i = 0; i < in; ++i) sum += row[i] * x[r * x_stride + i];
      const float v = sum + bias[o];
      y[r * y_stride + o] = relu ? std::max(v, 0.0f) : v;
    }
  }
}

#ifdef WINGMAN_X86

__attribute__((target("avx2,fma"))) inline float HorizontalSum(__m256 v) {
  const __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  const __m128 t = _mm_add_ps(s, _mm_movehl_ps(s, s));
  return _mm_cvtss_f32(_mm_add_ss(t, _mm_shuffle_ps(t, t, 1)));
}

// kOut output rows at a time against kRows inputs: every weight is read once per
// call, kOut x kRows independent accumulators in registers (enough to hide the
// FMA latency at one input).
template <int kRows, int kOut = (kRows == 1   ? 4
                                 : kRows == 2 ? 4
                                              : 2)>
__attribute__((target("avx2,fma"))) void LayerAvx2(const float* w, const float* bias, std::size_t in, std::size_t out,
                                                   const float* x, float* y, std::size_t x_stride, std::size_t y_stride,
                                                   bool relu) {
  const std::size_t vec = in / 8 * 8;
  auto finish = [&](std::size_t o, int r, float sum) {
    const float v = sum + bias[o];
    y[r * y_stride + o] = relu ? std::max(v, 0.0f) : v;
  };
  std::size_t o = 0;
  for (; o + kOut <= out; o += kOut) {
    const float* w0 = w + o * in;
    __m256 acc[kOut][kRows];
    for (int j = 0; j < kOut; ++j)
      for (int r = 0; r < kRows; ++r) acc[j][r] = _mm256_setzero_ps();
    for (std::size_t i = 0; i < vec; i += 8) {
      __m256 xv[kRows];
      for (int r = 0; r < kRows; ++r) xv[r] = _mm256_loadu_ps(x + r * x_stride + i);
      for (int j = 0; j < kOut; ++j) {
        const __m256 a = _mm256_loadu_ps(w0 + j * in + i);
        for (int r = 0; r < kRows; ++r) acc[j][r] = _mm256_fmadd_ps(a, xv[r], acc[j][r]);
      }
    }
    for (int j = 0; j < kOut; ++j) {
      const float* wj = w0 + j * in;
      for (int r = 0; r < kRows; ++r) {
        float sum = HorizontalSum(acc[j][r]);
        for (std::size_t i = vec; i < in; ++i) sum += wj[i] * x[r * x_stride + i];
        finish(o + j, r, sum);
      }
    }
  }
  for (; o < out; ++o) {  // the rows left over
    const float* w0 = w + o * in;
    for (int r = 0; r < kRows; ++r) {
      __m256 acc = _mm256_setzero_ps();
      for (std::size_t i = 0; i < vec; i += 8)
        acc = _mm256_fmadd_ps(_mm256_loadu_ps(w0 + i), _mm256_loadu_ps(x + r * x_stride + i), acc);
      float sum = HorizontalSum(acc);
      for (std::size_t i = vec; i < in; ++i) sum += w0[i] * x[r * x_stride + i];
      finish(o, r, sum);
    }
  }
}

#endif

using LayerFn = void (*)(const float*, const float*, std::size_t, std::size_t, const float*, float*, std::size_t,
                         std::size_t, bool);

LayerFn Kernel(int rows, bool vectorised) {
#ifdef WINGMAN_X86
  if (vectorised) {
    switch (rows) {
      case 1:
        return LayerAvx2<1>;
      case 2:
        return LayerAvx2<2>;
      case 3:
        return LayerAvx2<3>;
      default:
        return LayerAvx2<4>;
    }
  }
#else
  (void)vectorised;
#endif
  switch (rows) {
    case 1:
      return LayerPortable<1>;
    case 2:
      return LayerPortable<2>;
    case 3:
      return LayerPortable<3>;
    default:
      return LayerPortable<4>;
  }
}

}  // namespace

void DenseLayer(const float* weight, const float* bias, std::size_t in, std::size_t out, const float* x,
                std::size_t rows, float* y, bool relu) {
  static const bool vectorised = KernelSupported(MlpKernel::kAvx2);
  for (std::size_t first = 0; first < rows; first += 4) {
    const int block = static_cast<int>(std::min<std::size_t>(4, rows - first));
    Kernel(block, vectorised)(weight, bias, in, out, x + first * in, y + first * out, in, out, relu);
  }
}

}  // namespace wingman::rl
