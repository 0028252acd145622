#include "dist/communicator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dist/mpi.h"

namespace wingman::dist {
namespace {

TEST(LocalCommunicator, IsAJobOfOneRankWhoseCollectivesAreItsOwnValues) {
  Communicator& c = Local();
  EXPECT_EQ(c.rank(), 0);
  EXPECT_EQ(c.size(), 1);
  EXPECT_TRUE(c.root());
  std::vector<float> v = {1.5f, -2.0f};
  c.AllreduceSum(v);
  EXPECT_EQ(v, (std::vector<float>{1.5f, -2.0f}));
  const double mine[] = {3.0, 4.0};
  EXPECT_EQ(c.Allgather(mine), (std::vector<double>{3.0, 4.0}));
  EXPECT_EQ(c.GatherToRoot("abc"), (std::vector<std::string>{"abc"}));
  EXPECT_EQ(RankPrefix(c), "");
}

TEST(Dist, ShareOfSplitsEveryItemOnceWithTheRemainderFirst) {
  EXPECT_EQ(ShareOf(50, 0, 3), 17);
  EXPECT_EQ(ShareOf(50, 1, 3), 17);
  EXPECT_EQ(ShareOf(50, 2, 3), 16);
  for (int ranks = 1; ranks <= 7; ++ranks) {
    std::int64_t sum = 0;
    for (int r = 0; r < ranks; ++r) sum += ShareOf(1024, r, ranks);
    EXPECT_EQ(sum, 1024) << ranks;
  }
}

TEST(Dist, PackerRoundTripsDoublesAndStringsBitForBit) {
  Packer p;
  p.Put(0.1);
  p.Put(-0.0);
  p.Put(std::numeric_limits<double>::denorm_min());
  p.Put(std::string("blue-1\0x", 8));
  p.Put(std::string());
  Unpacker u(p.bytes());
  EXPECT_EQ(u.Double(), 0.1);
  EXPECT_TRUE(std::signbit(u.Double()));
  EXPECT_EQ(u.Double(), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(u.String(), std::string("blue-1\0x", 8));
  EXPECT_EQ(u.String(), "");
  EXPECT_TRUE(u.done());
}

TEST(Dist, UnpackerRefusesRecordsCutShort) {
  Packer p;
  p.Put(std::string("abcdef"));
  const std::string cut = p.bytes().substr(0, p.bytes().size() - 2);
  Unpacker u(cut);
  EXPECT_THROW(u.String(), std::runtime_error);
  const std::string half = p.bytes().substr(0, 4);
  Unpacker h(half);
  EXPECT_THROW(h.Double(), std::runtime_error);
}

TEST(Dist, WithoutALauncherThisProcessIsNoRankOfAJob) {
  // the test runs outside mpirun: wingman must then run as one process
  if (LaunchedByMpi()) GTEST_SKIP() << "started by an MPI launcher";
  int argc = 0;
  char** argv = nullptr;
  EXPECT_EQ(&JoinJob(&argc, &argv), &Local());
}

}  // namespace
}  // namespace wingman::dist
