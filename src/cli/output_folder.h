// Every command that writes a folder claims it first (io::RunFolder): the lock,
// the checks against another run's files, and a line saying what was moved aside.
#pragma once

#include <filesystem>

#include "io/run_folder.h"

namespace wingman::cli {

/// Claims `out` for `request` (io::RunFolder::Claim) and says on the log what it
/// moved aside or replaced there.
io::RunFolder ClaimOutputFolder(const std::filesystem::path& out, const io::RunRequest& request);

}  // namespace wingman::cli
