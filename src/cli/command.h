// A subcommand of `wingman`: each command's own file declares it on the app (its
// options, help and checks), and main() runs the one that parsed.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "dist/communicator.h"

namespace CLI {
class App;
}

namespace wingman::cli {

/// What every command may need beyond its own options.
struct CommandContext {
  std::vector<std::string> command_line;  // the arguments after the program, for each run's manifest
  dist::Communicator* world = nullptr;    // the ranks of an MPI job (one process: a job of one)
};

struct Command {
  CLI::App* app = nullptr;
  bool distributable = false;  // may run as an MPI job of several ranks
  std::function<int()> run;    // once parsed: runs it, errors reported; the exit code
};

/// The --force flag's help, the same for every command that writes a run folder.
inline constexpr const char* kForceHelp =
    "Replace the earlier run in --out: its files move aside to a sibling OUT.old-<time>";

}  // namespace wingman::cli
