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
  if (OneDnnMatmulKernel(/*bf16=*/true) == "unavailable") GTEST_SKIP() << "no bf16 matmul on this CPU";
  const ComputePlatform bf16 = CurrentPlatform(1, config::Gemm::kOneDnn, config::Precision::kBf16);
  const ComputePlatform fp32 = CurrentPlatform(1, config::Gemm::kOneDnn);
  ASSERT_TRUE(bf16.gemm.starts_with("onednn bf16 ")) << bf16.gemm;
  // the kernel named is the one for bf16 operands, which oneDNN implements apart from fp32's
  EXPECT_EQ(bf16.gemm.substr(std::string("onednn bf16 ").size()), OneDnnMatmulKernel(true));
  EXPECT_EQ(fp32.gemm, "onednn " + OneDnnMatmulKernel(false));
}

}  // namespace
}  // namespace wingman::rl
