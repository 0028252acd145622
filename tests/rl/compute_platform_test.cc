#include "rl/compute_platform.h"

#include <gtest/gtest.h>

#include <string>

#include "rl/onednn_matmul.h"
#include "rl/panel_kernels.h"

namespace wingman::rl {
namespace {

TEST(ComputePlatform, NamesTheKernelTheActorRunsTheBlasCoreAndTheThreads) {
  const ComputePlatform one = CurrentPlatform(1, config::Gemm::kBlas);
  EXPECT_EQ(one.mlp_kernel, KernelName(ResolveKernel(MlpKernel::kBest)));
  EXPECT_TRUE(one.gemm.starts_with("blas ")) << one.gemm;
  EXPECT_EQ(one.Describe(), "mlp " + one.mlp_kernel + ", " + one.gemm + ", 1 thread");
  EXPECT_EQ(CurrentPlatform(2, config::Gemm::kBlas).Describe(),
            "mlp " + one.mlp_kernel + ", " + one.gemm + ", 2 threads");
}

TEST(ComputePlatform, NamesOneDnnsMatmulImplementation) {
  const ComputePlatform onednn = CurrentPlatform(1, config::Gemm::kOneDnn);
  EXPECT_EQ(onednn.gemm, "onednn " + OneDnnMatmulKernel());
  EXPECT_NE(OneDnnMatmulKernel(), "unavailable");
}

TEST(ComputePlatform, NamesTheBf16KernelWhenTheOperandsAreBf16) {
  const ComputePlatform bf16 = CurrentPlatform(1, config::Gemm::kOneDnn, config::Precision::kBf16);
  EXPECT_EQ(bf16.gemm, "onednn bf16 " + OneDnnMatmulKernel(true));
  EXPECT_NE(bf16.Describe(), CurrentPlatform(1, config::Gemm::kOneDnn).Describe());
}

}  // namespace
}  // namespace wingman::rl
