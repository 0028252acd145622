// Helpers for the end-to-end tests that run the wingman binary.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace wingman::testing {

struct Result {
  int code;
  std::string output;  // stdout and stderr together
};

/// Runs `wingman ARGS` through the shell (so ARGS may redirect or use `timeout`).
inline Result RunWingman(const std::string& args, const std::string& prefix = "") {
  const std::string cmd = prefix + std::string(WINGMAN_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (pipe != nullptr && fgets(buf.data(), buf.size(), pipe) != nullptr) out += buf.data();
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

/// Runs wingman with `args`, its output into `log`, and sends it SIGTERM once a
/// line of the log holds `marker` (at once if it ends first): a stop at a known
/// point of a run, whatever the machine's speed. The result's code is wingman's.
inline Result RunWingmanStoppedAt(const std::string& args, const std::string& marker,
                                  const std::filesystem::path& log) {
  // (inside sh's double quotes: \$ reaches bash unexpanded)
  const std::string run = std::string(WINGMAN_BINARY) + " " + args + " > " + log.string() + " 2>&1 & pid=\\$!; ";
  const std::string wait = "until grep -qF '" + marker + "' " + log.string() +
                           " 2>/dev/null || ! kill -0 \\$pid 2>/dev/null; do sleep 0.01; done; ";
  const std::string cmd = "bash -c \"" + run + wait + "kill -TERM \\$pid 2>/dev/null; wait \\$pid\"";
  const int status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream out;
  out << in.rdbuf();
  return {WEXITSTATUS(status), out.str()};
}

inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::filesystem::path TempDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("wingman_cli_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

inline int CountLines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n' ? 1 : 0;
  return n;
}

}  // namespace wingman::testing
