// What a training run's floating-point results depend on beyond its seed and
// settings: the MLP kernel the actor's greedy pass runs (panel_kernels.h), the
// kernel the learner's GEMMs run (learner.gemm: oneDNN's matmul implementation,
// or the BLAS core OpenBLAS picks at load time or $OPENBLAS_CORETYPE names) and
// the learner's thread count. Two deterministic
// runs (learner.deterministic) on one platform give bit-identical weights; the
// platform is recorded in every model's provenance. No LibTorch.
#pragma once

#include <string>

#include "config/learner.h"

namespace wingman::rl {

struct ComputePlatform {
  std::string mlp_kernel;  // "avx512", "avx2" or "portable"
  // "onednn brg:avx512_core" (its matmul's implementation; "onednn bf16 brg:avx512_core_bf16" with bf16
  // operands), or "blas Haswell" (OpenBLAS's core, or "unknown")
  std::string gemm;
  int threads = 1;
  /// "mlp avx512, onednn brg:avx512_core, 1 thread"
  std::string Describe() const;
};

/// This process's platform for a learner of `threads` threads whose GEMMs run on
/// `gemm` with `precision` operands.
ComputePlatform CurrentPlatform(int threads, config::Gemm gemm, config::Precision precision = config::Precision::kFp32);

}  // namespace wingman::rl
