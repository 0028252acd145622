// The MPI tests' job (set by tests/dist/mpi_main.cc).
#pragma once

#include "dist/communicator.h"

namespace wingman::dist {

Communicator& World();

}  // namespace wingman::dist
