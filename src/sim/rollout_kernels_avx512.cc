// The SIMD kernels for AVX-512F (8 doubles), with libmvec's AVX-512 sin, cos, acos and exp.
// Compiled with -mavx512f -ffp-contract=off (CMakeLists.txt); run only where the CPU has it.
#include <immintrin.h>

#include "sim/kernel_table.h"

extern "C" __m512d _ZGVeN8v_sin(__m512d);
extern "C" __m512d _ZGVeN8v_cos(__m512d);
extern "C" __m512d _ZGVeN8v_acos(__m512d);
extern "C" __m512d _ZGVeN8v_exp(__m512d);

namespace wingman::sim::rollout_lanes {
namespace {

struct Avx512 {
  typedef double V __attribute__((vector_size(64)));  // __m512d without may_alias (a template argument)
  static constexpr int kWidth = 8;
  static V Set1(double a) { return _mm512_set1_pd(a); }
  static V Load(const double* p) { return _mm512_load_pd(p); }
  static void Store(double* p, V a) { _mm512_store_pd(p, a); }
  static void StoreUnaligned(double* p, V a) { _mm512_storeu_pd(p, a); }
  // minpd and maxpd (the second operand where either is NaN), as compare and blend:
  // GCC 12's _mm512_max_pd warns of its undefined pass-through operand
  static V Min(V a, V b) { return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(a, b, _CMP_LT_OQ), b, a); }
  static V Max(V a, V b) { return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(a, b, _CMP_GT_OQ), b, a); }
  static V Sin(V a) { return _ZGVeN8v_sin(a); }
  static V Cos(V a) { return _ZGVeN8v_cos(a); }
  static V Acos(V a) { return _ZGVeN8v_acos(a); }
  static V Exp(V a) { return _ZGVeN8v_exp(a); }
  static V Sqrt(V a) { return _mm512_maskz_sqrt_pd(0xFF, a); }  // _mm512_sqrt_pd: the same warning
  static V Abs(V a) {
    return _mm512_castsi512_pd(_mm512_and_si512(_mm512_castpd_si512(a), _mm512_set1_epi64(0x7fffffffffffffff)));
  }
  static unsigned LessMask(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
  static unsigned LessEqualMask(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_LE_OQ); }
  static unsigned GreaterMask(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
  static unsigned GreaterEqualMask(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_GE_OQ); }
  static V IfPositive(V a, V then, V otherwise) {
    return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(a, _mm512_setzero_pd(), _CMP_GT_OQ), otherwise, then);
  }
};

}  // namespace

const KernelTable& Avx512Kernels() {
  static constexpr KernelTable kTable = MakeKernelTable<Avx512>();
  return kTable;
}

}  // namespace wingman::sim::rollout_lanes
