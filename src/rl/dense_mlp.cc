#include "rl/dense_mlp.h"

#include <algorithm>
#include <cassert>
#include <stdexcept>
#include <string>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define WINGMAN_X86 1
#endif

namespace wingman::rl {

namespace {

// y[r][o] = bias[o] + sum_i W[o][i] x[r][i] for rows r < kRows, then ReLU unless last.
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
template <int kRows, int kOut = (kRows == 1 ? 4 : kRows == 2 ? 4 : 2)>
__attribute__((target("avx2,fma"))) void LayerAvx2(const float* w, const float* bias, std::size_t in,
                                                   std::size_t out, const float* x, float* y, std::size_t x_stride,
                                                   std::size_t y_stride, bool relu) {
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
      for (std::size_t i = 0; i < vec; i += 8) acc = _mm256_fmadd_ps(_mm256_loadu_ps(w0 + i), _mm256_loadu_ps(x + r * x_stride + i), acc);
      float sum = HorizontalSum(acc);
      for (std::size_t i = vec; i < in; ++i) sum += w0[i] * x[r * x_stride + i];
      finish(o, r, sum);
    }
  }
}

#endif

bool DetectVectorised() {
#ifdef WINGMAN_X86
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

using LayerFn = void (*)(const float*, const float*, std::size_t, std::size_t, const float*, float*, std::size_t,
                         std::size_t, bool);

LayerFn Kernel(int rows, bool vectorised) {
#ifdef WINGMAN_X86
  if (vectorised) {
    switch (rows) {
      case 1: return LayerAvx2<1>;
      case 2: return LayerAvx2<2>;
      case 3: return LayerAvx2<3>;
      default: return LayerAvx2<4>;
    }
  }
#else
  (void)vectorised;
#endif
  switch (rows) {
    case 1: return LayerPortable<1>;
    case 2: return LayerPortable<2>;
    case 3: return LayerPortable<3>;
    default: return LayerPortable<4>;
  }
}

}  // namespace

void DenseLayer(const float* weight, const float* bias, std::size_t in, std::size_t out, const float* x,
                std::size_t rows, float* y, bool relu) {
  const bool vectorised = DenseMlp::Vectorised();
  for (std::size_t first = 0; first < rows; first += 4) {
    const int block = static_cast<int>(std::min<std::size_t>(4, rows - first));
    Kernel(block, vectorised)(weight, bias, in, out, x + first * in, y + first * out, in, out, relu);
  }
}

bool DenseMlp::Vectorised() {
  static const bool vectorised = DetectVectorised();
  return vectorised;
}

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

}  // namespace wingman::rl
