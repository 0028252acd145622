// Golden determinism (as Box2D pins its samples): the SHA-256 of outputs of a
// few fixed runs, written down once. Any change of behaviour — dynamics,
// interception, the matrix game, allocation, RNG streams, the writers — changes
// a hash and fails here; a deliberate change updates the hash in the same
// commit and says why. The eval hashes are checked at 1, 2 and 8 worker threads,
// the trajectories under every rollout kernel the CPU runs.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "cli/cli_support.h"
#include "sim/rollout_kernels.h"

namespace wingman::testing {
namespace {

namespace fs = std::filesystem;

std::string Sha256(const fs::path& file) {
  std::string out;
  FILE* pipe = popen(("sha256sum " + file.string()).c_str(), "r");
  char buf[128] = {};
  if (pipe != nullptr && fgets(buf, sizeof buf, pipe) != nullptr) out = std::string(buf).substr(0, 64);
  if (pipe != nullptr) pclose(pipe);
  return out;
}

struct Golden {
  const char* args;
  const char* trajectory_sha256;
};

// Each golden run holds under every rollout kernel this CPU runs (sim/rollout_kernels.h):
// the scalar reference's, AVX2's and AVX-512's predictions make the same decisions.
void ExpectGoldenTrajectory(const Golden& g) {
  for (sim::SimdKernel kernel : {sim::SimdKernel::kScalar, sim::SimdKernel::kAvx2, sim::SimdKernel::kAvx512}) {
    if (!sim::SimdKernelSupported(kernel)) continue;
    const std::string name(sim::SimdKernelName(kernel));
    const fs::path out = TempDir("golden");
    const Result r =
        RunWingman(std::string("simulate ") + g.args + " --out " + out.string(), "WINGMAN_SIMD=" + name + " ");
    ASSERT_EQ(r.code, 0) << g.args << ": " << r.output;
    EXPECT_EQ(Sha256(out / "trajectory.csv"), g.trajectory_sha256)
        << g.args << " (" << name << " kernel): the engagement changed; if on purpose, update the hash with the reason";
    fs::remove_all(out);
  }
}

TEST(Golden, MatrixVersusMatrix2v2) {
  ExpectGoldenTrajectory({"--scenario 2v2 --red matrix --blue matrix --seed 5 --time-limit 120",
                          "3b3071c0b2cce0b147104d61439efddce6188c79b1a9ffd454e4d5a780420dc5"});
}

TEST(Golden, RandomVersusMatrix3v2) {
  ExpectGoldenTrajectory({"--scenario 3v2 --red random --blue matrix --seed 5 --time-limit 120",
                          "311816e6e245de00d80ff4443030e3816c6ea729a0bcc699f53af43dad7200a8"});
}

#ifdef WINGMAN_WITH_TORCH
TEST(Golden, ShippedTeamVersusMatrix2v2) {
  // the shipped models' forward passes (LibTorch's CPU kernels) decide every red action
  ExpectGoldenTrajectory({"--scenario 2v2 --red team-paper:" WINGMAN_SOURCE_DIR
                          "/models/team-pursuit.pt," WINGMAN_SOURCE_DIR
                          "/models/team-bait.pt --blue matrix --seed 5 --time-limit 120",
                          "edab6e183938aea10bd03ee861a366efdc6ec44a6b24fdb2cc0c3cb25446f6d1"});
}

// The shipped team as the main job flies it: behind the shield (its search decides
// where the network's choice is refused), and pure.
TEST(Golden, ShippedTeamBehindTheShieldVersusMatrix2v2) {
  ExpectGoldenTrajectory({"--scenario 2v2 --red team:" WINGMAN_SOURCE_DIR
                          "/models/team.pt+shield --blue matrix --seed 5 --time-limit 120",
                          "fcb3e476eee1abf42e4ee4e0e12f2553108002e8d98c2a33fd38118f6974344a"});
}

TEST(Golden, ShippedTeamPureVersusMatrix2v2) {
  ExpectGoldenTrajectory({"--scenario 2v2 --red team:" WINGMAN_SOURCE_DIR
                          "/models/team.pt --blue matrix --seed 5 --time-limit 120",
                          "4563aef3d38de1da44d142c117f0553922295c11294b7eacccccc73bf83d2c92"});
}
#endif

TEST(Golden, SmallEvalAtOneTwoAndEightJobs) {
  for (int jobs : {1, 2, 8}) {
    const fs::path out = TempDir("golden_eval");
    const Result r = RunWingman(
        "eval --scenarios 1v1,2v2 --time-limits 30,60 --episodes 6 --seed 41 --red random "
        "--blue matrix --jobs " +
        std::to_string(jobs) + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    // (with the paper's figures in the 2v2 60 s row: without them the bytes pinned before, e6c9ea66)
    EXPECT_EQ(Sha256(out / "winrates.json"), "5e6583fac4e87a01d976774eb2add545bbd4a337c68d7298763471fa9c5d052b")
        << jobs << " jobs";
    // (with the shield columns, empty for a red without one: without them the bytes pinned before, dd11d77f)
    EXPECT_EQ(Sha256(out / "episodes.csv"), "8ff3f14d0ebd6286bd2c992c161d075f0604261315cac1b7d59ac26456fd94a2")
        << jobs << " jobs";
    fs::remove_all(out);
  }
}

}  // namespace
}  // namespace wingman::testing
