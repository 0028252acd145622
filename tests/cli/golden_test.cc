// Golden determinism (as Box2D pins its samples): the SHA-256 of outputs of a
// few fixed runs, written down once. Any change of behaviour — dynamics,
// interception, the matrix game, allocation, RNG streams, the writers — changes
// a hash and fails here; a deliberate change updates the hash in the same
// commit and says why. The eval hashes are checked at 1, 2 and 8 worker threads.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "cli/cli_support.h"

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

void ExpectGoldenTrajectory(const Golden& g) {
  const fs::path out = TempDir("golden");
  const Result r = RunWingman(std::string("simulate ") + g.args + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << g.args << ": " << r.output;
  EXPECT_EQ(Sha256(out / "trajectory.csv"), g.trajectory_sha256)
      << g.args << ": the engagement changed; if on purpose, update the hash with the reason";
  fs::remove_all(out);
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
                          "389df5e480e619ba267e51fd64daf0882c045b06a6f44342a816a385a8e3968b"});
}

// The shipped team as the main job flies it: behind the shield (its search decides
// where the network's choice is refused), and pure.
TEST(Golden, ShippedTeamBehindTheShieldVersusMatrix2v2) {
  ExpectGoldenTrajectory({"--scenario 2v2 --red team:" WINGMAN_SOURCE_DIR
                          "/models/team.pt+shield --blue matrix --seed 5 --time-limit 120",
                          "55c629d7f5c86476642d06148edcc8d15dec13391ab57d726c8d63e86661291b"});
}

TEST(Golden, ShippedTeamPureVersusMatrix2v2) {
  ExpectGoldenTrajectory({"--scenario 2v2 --red team:" WINGMAN_SOURCE_DIR
                          "/models/team.pt --blue matrix --seed 5 --time-limit 120",
                          "9289b3efa82b02c53cfac75695b15616e2de9fa5fbde854cf5830bee2876a82d"});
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
    EXPECT_EQ(Sha256(out / "winrates.json"), "e6c9ea66d0302cea231e0120558d416d6b39ca11e1158665b44b1fc364aed2ed")
        << jobs << " jobs";
    // (with the shield columns, empty for a red without one: without them the bytes pinned before, dd11d77f)
    EXPECT_EQ(Sha256(out / "episodes.csv"), "8ff3f14d0ebd6286bd2c992c161d075f0604261315cac1b7d59ac26456fd94a2")
        << jobs << " jobs";
    fs::remove_all(out);
  }
}

}  // namespace
}  // namespace wingman::testing
