// The learner's GEMMs through oneDNN's matmul primitive (Debian's libdnnl, the
// same library LibTorch links). Its kernels are chosen by the CPU oneDNN finds
// (AVX-512 brgemm here), where OpenBLAS runs the core $OPENBLAS_CORETYPE names
// (Haswell's AVX2 on these machines): about 2x the fp32 GEMM rate at the
// learner's shapes (docs/speed.md). No LibTorch.
#pragma once

#include <cstdint>
#include <string>

namespace wingman::rl {

/// c = op(a) op(b), all row-major and dense: c is m x n; a is m x k (k x m when
/// `transpose_a`); b is k x n (n x k when `transpose_b`), on `threads` OpenMP
/// threads. With `bf16`, a and b are rounded to bfloat16 first (oneDNN's
/// reorder, round to nearest even) and multiplied by a bf16 kernel with fp32
/// accumulation; c stays fp32. Each shape's primitives are made once per calling
/// thread and thread count, and kept. Throws std::runtime_error on a oneDNN failure.
void OneDnnMatmul(const float* a, bool transpose_a, const float* b, bool transpose_b, float* c, std::int64_t m,
                  std::int64_t n, std::int64_t k, int threads, bool bf16 = false);

/// The implementation oneDNN picks for a matmul here (bf16 operands with `bf16`),
/// e.g. "brg:avx512_core" or "brg:avx512_core_bf16".
std::string OneDnnMatmulKernel(bool bf16 = false);

}  // namespace wingman::rl
