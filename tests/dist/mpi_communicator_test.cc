// The MPI communicator's collectives, on every rank of an mpirun job.
#include <gtest/gtest.h>

#include <numeric>
#include <string>
#include <vector>

#include "dist/mpi.h"
#include "tests/dist/mpi_world.h"

namespace wingman::dist {
namespace {

TEST(MpiCommunicator, RunsAsSeveralRanks) {
  EXPECT_TRUE(LaunchedByMpi());
  EXPECT_GE(World().size(), 2) << "run under mpirun -np 2 or more";
  EXPECT_LT(World().rank(), World().size());
}

TEST(MpiCommunicator, AllreduceSumsOverRanks) {
  Communicator& w = World();
  std::vector<float> v(1000);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(w.rank() + 1) * static_cast<float>(i);
  w.AllreduceSum(v);
  const float ranks_sum = static_cast<float>(w.size() * (w.size() + 1) / 2);
  for (std::size_t i = 0; i < v.size(); ++i) ASSERT_EQ(v[i], ranks_sum * static_cast<float>(i)) << i;
}

TEST(MpiCommunicator, AllgatherListsEveryRankInOrder) {
  Communicator& w = World();
  const double mine[] = {static_cast<double>(w.rank()), 0.5 + w.rank()};
  const std::vector<double> all = w.Allgather(mine);
  ASSERT_EQ(all.size(), 2u * w.size());
  for (int r = 0; r < w.size(); ++r) {
    EXPECT_EQ(all[2 * r], r);
    EXPECT_EQ(all[2 * r + 1], 0.5 + r);
  }
}

TEST(MpiCommunicator, GatherBringsEveryRanksBytesToRankZero) {
  Communicator& w = World();
  const std::string mine(static_cast<std::size_t>(w.rank()) * 3, static_cast<char>('a' + w.rank()));  // rank 0: empty
  const std::vector<std::string> parts = w.GatherToRoot(mine);
  if (!w.root()) {
    EXPECT_TRUE(parts.empty());
    return;
  }
  ASSERT_EQ(parts.size(), static_cast<std::size_t>(w.size()));
  for (int r = 0; r < w.size(); ++r) EXPECT_EQ(parts[r], std::string(r * 3u, static_cast<char>('a' + r)));
}

TEST(MpiCommunicator, BroadcastSendsRankZerosBytes) {
  Communicator& w = World();
  std::string bytes = w.root() ? std::string("from rank 0\0with a zero", 23) : std::string("other");
  w.Broadcast(bytes);
  EXPECT_EQ(bytes, std::string("from rank 0\0with a zero", 23));
}

}  // namespace
}  // namespace wingman::dist
