#include "rl/compute_platform.h"

#include <gtest/gtest.h>

#include <string>

#include "rl/panel_kernels.h"

namespace wingman::rl {
namespace {

TEST(ComputePlatform, NamesTheKernelTheActorRunsTheBlasCoreAndTheThreads) {
  const ComputePlatform one = CurrentPlatform(1);
  EXPECT_EQ(one.mlp_kernel, KernelName(ResolveKernel(MlpKernel::kBest)));
  EXPECT_FALSE(one.blas_core.empty());
  EXPECT_EQ(one.Describe(), "mlp " + one.mlp_kernel + ", blas " + one.blas_core + ", 1 thread");
  EXPECT_EQ(CurrentPlatform(2).Describe(), "mlp " + one.mlp_kernel + ", blas " + one.blas_core + ", 2 threads");
}

}  // namespace
}  // namespace wingman::rl
