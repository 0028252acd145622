// What a training run's floating-point results depend on beyond its seed and
// settings: the MLP kernel the actor's greedy pass runs (panel_kernels.h), the
// BLAS core the learner's GEMMs run (OpenBLAS picks it at load time, or
// $OPENBLAS_CORETYPE does) and the learner's thread count. Two deterministic
// runs (learner.deterministic) on one platform give bit-identical weights; the
// platform is recorded in every model's provenance. No LibTorch.
#pragma once

#include <string>

namespace wingman::rl {

struct ComputePlatform {
  std::string mlp_kernel;  // "avx512", "avx2" or "portable"
  std::string blas_core;   // OpenBLAS's core name ("Haswell", "SkylakeX", ...), or "unknown"
  int blas_threads = 1;
  /// "mlp avx2, blas Haswell, 1 thread"
  std::string Describe() const;
};

/// This process's platform for a learner of `blas_threads` threads.
ComputePlatform CurrentPlatform(int blas_threads);

}  // namespace wingman::rl
