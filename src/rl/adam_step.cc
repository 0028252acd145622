#include "rl/adam_step.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <ATen/Parallel.h>

namespace wingman::rl {

namespace {

// m = b1 m + (1 - b1) g; v = b2 v + (1 - b2) g^2; p -= step (m / (sqrt(v) / sqrt_bc2 + eps))
// (g scaled by grad_scale first: gradient clipping folded into the same pass)
struct AdamScalars {
  float b1, one_minus_b1, b2, one_minus_b2, sqrt_bc2, eps, step, grad_scale;
};

void AdamRangePortable(const AdamScalars& s, float* p, const float* g, float* m, float* v, std::int64_t n) {
  for (std::int64_t i = 0; i < n; ++i) {
    const float gi = g[i] * s.grad_scale;
    m[i] = m[i] * s.b1 + gi * s.one_minus_b1;
    v[i] = v[i] * s.b2 + s.one_minus_b2 * gi * gi;
    p[i] -= s.step * (m[i] / (std::sqrt(v[i]) / s.sqrt_bc2 + s.eps));
  }
}

#if defined(__x86_64__)
__attribute__((target("avx2,fma"))) void AdamRangeAvx2(const AdamScalars& s, float* p, const float* g, float* m,
                                                       float* v, std::int64_t n) {
  const __m256 b1 = _mm256_set1_ps(s.b1), c1 = _mm256_set1_ps(s.one_minus_b1), b2 = _mm256_set1_ps(s.b2),
               c2 = _mm256_set1_ps(s.one_minus_b2), bc = _mm256_set1_ps(s.sqrt_bc2), eps = _mm256_set1_ps(s.eps),
               step = _mm256_set1_ps(s.step), scale = _mm256_set1_ps(s.grad_scale);
  std::int64_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256 gi = _mm256_mul_ps(_mm256_loadu_ps(g + i), scale);
    const __m256 mi = _mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(m + i), b1), _mm256_mul_ps(gi, c1));
    const __m256 vi =
        _mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(v + i), b2), _mm256_mul_ps(_mm256_mul_ps(c2, gi), gi));
    const __m256 denom = _mm256_add_ps(_mm256_div_ps(_mm256_sqrt_ps(vi), bc), eps);
    _mm256_storeu_ps(m + i, mi);
    _mm256_storeu_ps(v + i, vi);
    _mm256_storeu_ps(p + i, _mm256_sub_ps(_mm256_loadu_ps(p + i), _mm256_mul_ps(step, _mm256_div_ps(mi, denom))));
  }
  AdamRangePortable(s, p + i, g + i, m + i, v + i, n - i);
}
#endif

}  // namespace

void FusedAdamStep(torch::optim::Adam& adam, float grad_scale) {
#if defined(__x86_64__)
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#endif
  torch::NoGradGuard no_grad;
  for (auto& group : adam.param_groups()) {
    const auto& options = static_cast<const torch::optim::AdamOptions&>(group.options());
    TORCH_CHECK(!options.amsgrad() && options.weight_decay() == 0.0,
                "FusedAdamStep: AMSGrad and weight decay are not fused");
    const auto [beta1, beta2] = options.betas();
    for (auto& p : group.params()) {
      if (!p.grad().defined()) continue;
      // the state as LibTorch's Adam keeps it (and a checkpoint saves it)
      const std::string key = c10::guts::to_string(p.unsafeGetTensorImpl());
      auto& states = adam.state();
      if (states.find(key) == states.end()) {
        auto fresh = std::make_unique<torch::optim::AdamParamState>();
        fresh->step(0);
        fresh->exp_avg(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        fresh->exp_avg_sq(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        states[key] = std::move(fresh);
      }
      auto& state = static_cast<torch::optim::AdamParamState&>(*states[key]);
      state.step(state.step() + 1);
      const double bias_correction1 = 1 - std::pow(beta1, static_cast<double>(state.step()));
      const double bias_correction2 = 1 - std::pow(beta2, static_cast<double>(state.step()));
      const AdamScalars s{static_cast<float>(beta1),
                          static_cast<float>(1 - beta1),
                          static_cast<float>(beta2),
                          static_cast<float>(1 - beta2),
                          static_cast<float>(std::sqrt(bias_correction2)),
                          static_cast<float>(options.eps()),
                          static_cast<float>(options.lr() / bias_correction1),
                          grad_scale};
      TORCH_CHECK(p.is_contiguous() && p.scalar_type() == torch::kFloat32,
                  "FusedAdamStep: a parameter that is not contiguous float32");
      const torch::Tensor grad = p.grad().contiguous();
      float* pd = p.data_ptr<float>();
      const float* g = grad.data_ptr<float>();
      float* m = state.exp_avg().data_ptr<float>();
      float* v = state.exp_avg_sq().data_ptr<float>();
      at::parallel_for(0, p.numel(), 1 << 15, [&](std::int64_t begin, std::int64_t end) {
#if defined(__x86_64__)
        if (avx2) return AdamRangeAvx2(s, pd + begin, g + begin, m + begin, v + begin, end - begin);
#endif
        AdamRangePortable(s, pd + begin, g + begin, m + begin, v + begin, end - begin);
      });
    }
  }
}

double GradientNorm(const QNetwork& network) {
  double total = 0.0;
  for (const auto& p : network->parameters()) {
    if (!p.grad().defined()) continue;
    const torch::Tensor g = p.grad().contiguous();
    const float* d = g.data_ptr<float>();
    const std::int64_t n = g.numel();
    for (std::int64_t begin = 0; begin < n; begin += 4096) {  // float partial sums, added in double
      float part[8] = {};
      const std::int64_t end = std::min(n, begin + 4096), vec = begin + (end - begin) / 8 * 8;
      for (std::int64_t i = begin; i < vec; i += 8)
        for (int j = 0; j < 8; ++j) part[j] += d[i + j] * d[i + j];
      for (std::int64_t i = vec; i < end; ++i) part[0] += d[i] * d[i];
      for (float x : part) total += x;
    }
  }
  return std::sqrt(total);
}

}  // namespace wingman::rl
