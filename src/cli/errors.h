// User-facing errors: one line, naming what was wrong and what was expected.
#pragma once

#include <functional>
#include <stdexcept>

#include "dist/communicator.h"

namespace wingman::cli {

/// A bad argument or input; the command exits non-zero with its message.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs `body`, turning any exception into one "wingman: error: ..." line on
/// stderr and exit code 1 (2 for usage errors and refused output folders, 75,
/// io::kExitFolderLocked, for a folder another run holds). A rank of a job of several
/// names itself in the line and then ends the whole job (MPI_Abort): the other
/// ranks may be waiting for it in a collective.
int ReportErrors(const char* command, const std::function<int()>& body, dist::Communicator& comm = dist::Local());

}  // namespace wingman::cli
