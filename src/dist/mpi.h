// The MPI job this process belongs to, when mpirun (or mpiexec, srun) started it.
// Without a launcher Wingman never initialises MPI and runs as one process.
#pragma once

#include "dist/communicator.h"

namespace wingman::dist {

/// Whether a launcher started this process as a rank of an MPI job (OpenMPI's,
/// MPICH's or PMIx's rank variables in the environment).
bool LaunchedByMpi();

/// Whether this build can join an MPI job (built with WINGMAN_WITH_MPI).
bool MpiAvailable();

/// MPI_Init (with threads: only the calling thread makes MPI calls) when
/// LaunchedByMpi(), and the job's world communicator, finalised at exit; the
/// one-process Local() otherwise. Throws std::runtime_error when a launcher
/// started this process but the build has no MPI.
Communicator& JoinJob(int* argc, char*** argv);

}  // namespace wingman::dist
