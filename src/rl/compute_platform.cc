#include "rl/compute_platform.h"

#include <dlfcn.h>
#include <fmt/format.h>

#include "rl/onednn_matmul.h"
#include "rl/panel_kernels.h"

namespace wingman::rl {

namespace {

// Looked up at run time: the BLAS the process loaded may be another (Debian's
// alternatives), which exports no such function.
std::string BlasCoreName() {
  using CoreName = char* (*)();
  void* symbol = ::dlsym(RTLD_DEFAULT, "openblas_get_corename");
  if (symbol == nullptr) return "unknown";
  const char* name = reinterpret_cast<CoreName>(symbol)();
  return name != nullptr && *name != '\0' ? name : "unknown";
}

}  // namespace

std::string ComputePlatform::Describe() const {
  return fmt::format("mlp {}, {}, {} thread{}", mlp_kernel, gemm, threads, threads == 1 ? "" : "s");
}

ComputePlatform CurrentPlatform(int threads, config::Gemm gemm, config::Precision precision) {
  const bool bf16 = precision == config::Precision::kBf16;
  std::string kernel = "blas " + BlasCoreName();
  if (gemm == config::Gemm::kOneDnn) kernel = (bf16 ? "onednn bf16 " : "onednn ") + OneDnnMatmulKernel(bf16);
  return {std::string(KernelName(ResolveKernel(MlpKernel::kBest))), kernel, threads};
}

}  // namespace wingman::rl
