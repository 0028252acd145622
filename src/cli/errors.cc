#include "cli/errors.h"

#include <cstdio>
#include <exception>
#include <string>

#include "io/run_folder.h"

namespace wingman::cli {

namespace {

std::string OneLine(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

}  // namespace

int ReportErrors(const char* command, const std::function<int()>& body, dist::Communicator& comm) {
  int code = 0;
  try {
    return body();
  } catch (const UsageError& e) {
    std::fprintf(stderr, "wingman %s: error: %s%s\n", command, dist::RankPrefix(comm).c_str(),
                 OneLine(e.what()).c_str());
    code = 2;
  } catch (const io::FolderLockedError& e) {
    std::fprintf(stderr, "wingman %s: error: %s%s\n", command, dist::RankPrefix(comm).c_str(),
                 OneLine(e.what()).c_str());
    code = io::kExitFolderLocked;
  } catch (const io::FolderRefusedError& e) {
    std::fprintf(stderr, "wingman %s: error: %s%s\n", command, dist::RankPrefix(comm).c_str(),
                 OneLine(e.what()).c_str());
    code = 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wingman %s: error: %s%s\n", command, dist::RankPrefix(comm).c_str(),
                 OneLine(e.what()).c_str());
    code = 1;
  }
  if (comm.size() > 1) {
    std::fflush(stderr);
    comm.Abort(code);
  }
  return code;
}

}  // namespace wingman::cli
