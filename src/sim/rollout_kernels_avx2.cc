// The SIMD kernels for AVX2 (4 doubles), with libmvec's AVX2 sin, cos, acos and exp.
// Compiled with -mavx2 -mfma -ffp-contract=off (CMakeLists.txt); run only where the CPU has them.
#include <immintrin.h>

#include "sim/kernel_table.h"

extern "C" __m256d _ZGVdN4v_sin(__m256d);
extern "C" __m256d _ZGVdN4v_cos(__m256d);
extern "C" __m256d _ZGVdN4v_acos(__m256d);
extern "C" __m256d _ZGVdN4v_exp(__m256d);

namespace wingman::sim::rollout_lanes {
namespace {

struct Avx2 {
  typedef double V __attribute__((vector_size(32)));  // __m256d without may_alias (a template argument)
  static constexpr int kWidth = 4;
  static V Set1(double a) { return _mm256_set1_pd(a); }
  static V Load(const double* p) { return _mm256_load_pd(p); }
  static void Store(double* p, V a) { _mm256_store_pd(p, a); }
  static void StoreUnaligned(double* p, V a) { _mm256_storeu_pd(p, a); }
  static V Min(V a, V b) { return _mm256_min_pd(a, b); }
  static V Max(V a, V b) { return _mm256_max_pd(a, b); }
  static V Sin(V a) { return _ZGVdN4v_sin(a); }
  static V Cos(V a) { return _ZGVdN4v_cos(a); }
  static V Acos(V a) { return _ZGVdN4v_acos(a); }
  static V Exp(V a) { return _ZGVdN4v_exp(a); }
  static V Sqrt(V a) { return _mm256_sqrt_pd(a); }
  static V Abs(V a) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a); }
  static unsigned LessMask(V a, V b) {
    return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(a, b, _CMP_LT_OQ)));
  }
  static unsigned LessEqualMask(V a, V b) {
    return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(a, b, _CMP_LE_OQ)));
  }
  static unsigned GreaterMask(V a, V b) {
    return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(a, b, _CMP_GT_OQ)));
  }
  static unsigned GreaterEqualMask(V a, V b) {
    return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(a, b, _CMP_GE_OQ)));
  }
  static V IfPositive(V a, V then, V otherwise) {
    return _mm256_blendv_pd(otherwise, then, _mm256_cmp_pd(a, _mm256_setzero_pd(), _CMP_GT_OQ));
  }
};

}  // namespace

const KernelTable& Avx2Kernels() {
  static constexpr KernelTable kTable = MakeKernelTable<Avx2>();
  return kTable;
}

}  // namespace wingman::sim::rollout_lanes
