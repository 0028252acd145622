// The main of the tests that run as the ranks of an MPI job (mpirun -np N, see
// tests/CMakeLists.txt): every rank runs every test; a failure on any rank fails
// the job.
#include <gtest/gtest.h>

#include "dist/mpi.h"
#include "tests/dist/mpi_world.h"

namespace wingman::dist {

Communicator* g_world = nullptr;

Communicator& World() { return *g_world; }

}  // namespace wingman::dist

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  wingman::dist::g_world = &wingman::dist::JoinJob(&argc, &argv);
  const int failed = RUN_ALL_TESTS() != 0 ? 1 : 0;
  // every rank learns whether any rank failed, so that none reports a pass alone
  const double mine[] = {static_cast<double>(failed)};
  int any = 0;
  for (double f : wingman::dist::World().Allgather(mine)) any = any || f != 0.0;
  return any;
}
