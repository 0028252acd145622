#include "cli/output_folder.h"

#include <spdlog/spdlog.h>

namespace wingman::cli {

io::RunFolder ClaimOutputFolder(const std::filesystem::path& out, const io::RunRequest& request) {
  io::RunFolder folder = io::RunFolder::Claim(out, request);
  if (!folder.moved_aside().empty()) {
    spdlog::info("{}: --force: moved the earlier run's files in {} aside to {}", request.command, out.string(),
                 folder.moved_aside().string());
  } else if (folder.replaced() > 0) {
    spdlog::info("{}: replacing the {} file(s) of the earlier {} in {}", request.command, folder.replaced(),
                 request.command, out.string());
  }
  return folder;
}

}  // namespace wingman::cli
