#include "io/run_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <ctime>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>
#include <thread>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "wingman_commit.h"  // generated at build time (cmake/commit.cmake)

#ifndef WINGMAN_VERSION
#define WINGMAN_VERSION "unknown"
#endif

namespace wingman::io {

namespace fs = std::filesystem;

namespace {

std::string OsError(int error) { return std::system_category().message(error); }

// The time now in UTC, as ISO 8601 ("2026-12-21T13:10:45Z") or compact for a
// folder name ("20261221T131045Z").
std::string UtcNow(bool compact) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, compact ? "%Y%m%dT%H%M%SZ" : "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// Whether a top-level entry is the folder's own bookkeeping, never a run's file.
bool IsBookkeeping(const std::string& name) {
  return name == kLockFileName || name == kManifestFileName ||
         name.rfind(std::string(".") + kManifestFileName + ".tmp", 0) == 0;
}

// Every file under `dir` (relative paths, sorted): regular files, links and the
// rest, not directories; without the folder's bookkeeping and without run
// folders nested inside it (a directory holding its own manifest or lock).
std::vector<std::string> ListFiles(const fs::path& folder) {
  const fs::path dir = folder.has_filename() ? folder : folder.parent_path();  // "d/" is d
  std::vector<std::string> files;
  std::error_code ec;
  fs::recursive_directory_iterator it(dir, ec), end;
  if (ec) throw std::runtime_error(fmt::format("cannot read {}: {}", dir.string(), ec.message()));
  for (; it != end; it.increment(ec)) {
    if (ec) throw std::runtime_error(fmt::format("cannot read {}: {}", dir.string(), ec.message()));
    const fs::path& p = it->path();
    if (it.depth() == 0 && IsBookkeeping(p.filename().string())) continue;
    if (it->is_directory(ec) && !it->is_symlink(ec)) {
      if (fs::exists(fs::symlink_status(p / kManifestFileName)) || fs::exists(fs::symlink_status(p / kLockFileName)))
        it.disable_recursion_pending();
      continue;
    }
    files.push_back(p.lexically_relative(dir).string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// A training's results or its checkpoint: what a rerun from scratch would destroy.
bool HasTraining(const std::vector<std::string>& files) {
  for (const std::string& f : files) {
    const fs::path p(f);
    const std::string name = p.filename().string();
    const std::string parent = p.parent_path().filename().string();
    if (name == "model.pt" || name == "metrics.csv" || name == "pairings.json" ||  // a ladder's progress too
        (name == "state.json" && (parent == "checkpoint" || parent == "checkpoint.old")))
      return true;
  }
  return false;
}

std::vector<std::string> Minus(const std::vector<std::string>& all, const std::vector<std::string>& some) {
  const std::set<std::string> drop(some.begin(), some.end());
  std::vector<std::string> rest;
  for (const std::string& f : all)
    if (drop.count(f) == 0) rest.push_back(f);
  return rest;
}

// What an earlier run's manifest says.
struct Manifest {
  std::string command, started, outcome;
  std::vector<std::string> arguments;
  std::optional<std::vector<std::string>> files;  // none: the run did not end
  std::vector<std::string> kept;
};

std::vector<std::string> RelativePaths(const nlohmann::json& list, const fs::path& file) {
  std::vector<std::string> paths;
  for (const auto& item : list) {
    const std::string s = item.get<std::string>();
    const fs::path p = fs::path(s).lexically_normal();
    // a manifest only ever names files inside its folder
    if (s.empty() || p.is_absolute() || *p.begin() == ".." || IsBookkeeping(p.string()))
      throw std::runtime_error(fmt::format("{}: lists '{}', not a file inside the folder", file.string(), s));
    paths.push_back(p.string());
  }
  return paths;
}

std::optional<Manifest> ReadManifest(const fs::path& dir) {
  const fs::path file = dir / kManifestFileName;
  if (!fs::exists(fs::symlink_status(file))) return std::nullopt;
  Manifest m;
  try {
    if (!fs::is_regular_file(fs::symlink_status(file))) throw std::runtime_error("not a regular file");
    std::ifstream in(file);
    const nlohmann::json j = nlohmann::json::parse(in);
    m.command = j.at("command").get<std::string>();
    m.started = j.value("started", std::string("an unknown time"));
    if (j.contains("outcome") && j["outcome"].is_string()) m.outcome = j["outcome"].get<std::string>();
    if (j.contains("arguments") && j["arguments"].is_array())
      for (const auto& a : j["arguments"]) m.arguments.push_back(a.get<std::string>());
    if (j.contains("files") && j["files"].is_array()) m.files = RelativePaths(j["files"], file);
    if (j.contains("kept") && j["kept"].is_array()) m.kept = RelativePaths(j["kept"], file);
  } catch (const std::exception& e) {
    throw FolderRefusedError(fmt::format("{}: not a Wingman run manifest ({}); move it away or choose another --out",
                                         file.string(), e.what()));
  }
  return m;
}

// "wingman train --stage x --out d" as the manifest recorded it.
std::string CommandLine(const Manifest& m) {
  std::string line = "wingman";
  for (const std::string& a : m.arguments) line += " " + a;
  return m.arguments.empty() ? "wingman " + m.command : line;
}

// Removes the directories of `files` under `dir` that are empty now, deepest first.
void PruneEmptyDirectories(const fs::path& dir, const std::vector<std::string>& files) {
  std::set<fs::path, std::greater<>> parents;
  for (const std::string& f : files)
    for (fs::path p = fs::path(f).parent_path(); !p.empty(); p = p.parent_path()) parents.insert(p);
  for (const fs::path& p : parents) {
    std::error_code ec;
    if (fs::is_directory(dir / p, ec) && fs::is_empty(dir / p, ec)) fs::remove(dir / p, ec);
  }
}

// A new sibling of `dir` for its earlier run's files: DIR.old-<UTC time>[-N].
fs::path MakeAsideFolder(const fs::path& dir) {
  fs::path full = fs::absolute(dir).lexically_normal();
  if (!full.has_filename()) full = full.parent_path();  // "d/" names d
  const std::string base = full.filename().string() + ".old-" + UtcNow(true);
  for (int n = 1;; ++n) {
    const fs::path aside = full.parent_path() / (n == 1 ? base : fmt::format("{}-{}", base, n));
    std::error_code ec;
    if (fs::create_directory(aside, ec)) return aside;
    if (ec || n == 100)
      throw std::runtime_error(fmt::format("cannot create {} to move the earlier run aside: {}", aside.string(),
                                           ec ? ec.message() : "it exists"));
  }
}

// Moves `files` (and the earlier manifest) from `dir` into `aside`, each by one
// rename: every file is whole, in one place or the other.
void MoveAside(const fs::path& dir, const std::vector<std::string>& files, const fs::path& aside) {
  auto move = [&](const fs::path& relative) {
    const fs::path from = dir / relative, to = aside / relative;
    if (!fs::exists(fs::symlink_status(from))) return;
    std::error_code ec;
    fs::create_directories(to.parent_path(), ec);
    if (!ec) fs::rename(from, to, ec);
    if (ec)
      throw std::runtime_error(fmt::format("cannot move {} aside to {}: {}", from.string(), to.string(), ec.message()));
  };
  for (const std::string& f : files) move(f);
  move(kManifestFileName);
  PruneEmptyDirectories(dir, files);
}

void RemoveFiles(const fs::path& dir, const std::vector<std::string>& files) {
  for (const std::string& f : files) {
    std::error_code ec;
    fs::remove(dir / f, ec);
    if (ec) throw std::runtime_error(fmt::format("cannot remove {}: {}", (dir / f).string(), ec.message()));
  }
  PruneEmptyDirectories(dir, files);
}

// The pid another run wrote into the lock file (it writes it right after taking
// the lock: a moment's wait covers a run that has just taken it).
std::string HolderPid(int fd) {
  for (int attempt = 0; attempt < 50; ++attempt) {
    char text[32] = {};
    const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
    std::string pid(text, n > 0 ? static_cast<std::size_t>(n) : 0);
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    if (!pid.empty() && pid.find_first_not_of("0123456789") == std::string::npos) return pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return "unknown";
}

// A folder holding files but no manifest: refused, unless a training from before
// manifests is resumed (then its files are all the run's own).
void CheckUnrecorded(const fs::path& dir, const std::vector<std::string>& files, const RunRequest& request) {
  if (request.trains && request.resume && HasTraining(files)) return;
  if (request.trains && HasTraining(files)) {
    throw FolderRefusedError(
        fmt::format("{} holds a training with no run manifest ({}), written before manifests: "
                    "continue it with --resume, or move it away yourself (--force replaces only "
                    "what a manifest lists)",
                    dir.string(), kManifestFileName));
  }
  throw FolderRefusedError(
      fmt::format("{} holds {} file(s) that no Wingman run recorded (no {}): refusing to write "
                  "there, nothing was changed; choose an empty or new --out",
                  dir.string(), files.size(), kManifestFileName));
}

int TakeLock(const fs::path& dir) {
  const fs::path lock = dir / kLockFileName;
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) throw std::runtime_error(fmt::format("cannot open the lock file {}: {}", lock.string(), OsError(errno)));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    if (error == EWOULDBLOCK) {
      const std::string pid = HolderPid(fd);
      ::close(fd);
      throw FolderLockedError(
          fmt::format("{} is in use by another Wingman run (pid {}, lock {}): wait for it to end, "
                      "or choose another --out",
                      dir.string(), pid, lock.string()));
    }
    ::close(fd);
    throw std::runtime_error(fmt::format("cannot lock {}: {}", lock.string(), OsError(error)));
  }
  const std::string pid = fmt::format("{}\n", static_cast<long>(::getpid()));
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const int error = errno;
    ::close(fd);
    throw std::runtime_error(fmt::format("cannot write {}: {}", lock.string(), OsError(error)));
  }
  return fd;
}

}  // namespace

RunFolder RunFolder::Claim(const fs::path& dir, const RunRequest& request) {
  // a folder no Wingman run has claimed is judged before the lock file is made in it,
  // so that a refused folder of the user's own files is left exactly as it was
  std::error_code ec;
  if (fs::is_directory(dir, ec) && !fs::exists(fs::symlink_status(dir / kLockFileName)) &&
      !fs::exists(fs::symlink_status(dir / kManifestFileName))) {
    const std::vector<std::string> files = ListFiles(dir);
    if (!files.empty()) CheckUnrecorded(dir, files, request);
  }
  EnsureDirectory(dir);
  RunFolder folder;
  folder.dir_ = dir;
  folder.request_ = request;
  folder.started_ = UtcNow(false);
  folder.lock_fd_ = TakeLock(dir);  // released by the destructor, or the process's end

  const std::vector<std::string> files = ListFiles(dir);
  const std::optional<Manifest> earlier = ReadManifest(dir);
  const std::string force_hint = fmt::format("--force moves its files aside to a sibling {}.old-<time>", dir.string());
  if (files.empty()) {
    // nothing of any run's (at most a manifest): a fresh folder
  } else if (!earlier) {
    CheckUnrecorded(dir, files, request);
    folder.continued_ = true;  // a training from before run manifests: all of it its own
  } else {
    std::vector<std::string> own = earlier->files ? *earlier->files : Minus(files, earlier->kept);
    std::erase_if(own, [&](const std::string& f) { return !fs::exists(fs::symlink_status(dir / f)); });
    const bool same = earlier->command == request.command;
    const bool training = same && request.trains && HasTraining(files);
    if (!same && request.resume) {
      throw FolderRefusedError(
          fmt::format("{} holds the output of `{}`, which --resume cannot continue: choose another "
                      "--out, or {}",
                      dir.string(), CommandLine(*earlier), force_hint));
    }
    if (!same && !request.force) {
      throw FolderRefusedError(
          fmt::format("{} holds the output of another command, `{}` (started {}): choose another "
                      "--out, or {}",
                      dir.string(), CommandLine(*earlier), earlier->started, force_hint));
    }
    if (request.force) {
      folder.moved_aside_ = MakeAsideFolder(dir);
      MoveAside(dir, own, folder.moved_aside_);
      folder.kept_ = ListFiles(dir);
    } else if (training && request.resume) {
      folder.continued_ = true;
      folder.kept_ = earlier->kept;
    } else if (training) {
      const std::string run = request.command == "ladder" ? "ladder" : "training";  // the long runs that resume
      const std::string what = (earlier->outcome == "finished" ? "a finished " : "a started ") + run;
      throw FolderRefusedError(
          fmt::format("{} holds {} (`{}`, started {}): continue it with --resume, or start over "
                      "with --force, which moves its files aside to a sibling {}.old-<time>",
                      dir.string(), what, CommandLine(*earlier), earlier->started, dir.string()));
    } else if (request.trains) {
      folder.kept_ = earlier->kept;  // a training that never reached its first checkpoint: taken over
    } else {
      // eval, simulate: their earlier output goes as a whole, the user's files stay
      RemoveFiles(dir, own);
      folder.replaced_ = own.size();
      folder.kept_ = ListFiles(dir);
    }
  }
  folder.WriteManifest("", "", nullptr);
  return folder;
}

RunFolder::RunFolder(RunFolder&& other) noexcept { *this = std::move(other); }

RunFolder& RunFolder::operator=(RunFolder&& other) noexcept {
  if (this != &other) {
    if (lock_fd_ >= 0) ::close(lock_fd_);
    dir_ = std::move(other.dir_);
    lock_fd_ = std::exchange(other.lock_fd_, -1);
    request_ = std::move(other.request_);
    started_ = std::move(other.started_);
    kept_ = std::move(other.kept_);
    moved_aside_ = std::move(other.moved_aside_);
    replaced_ = other.replaced_;
    continued_ = other.continued_;
  }
  return *this;
}

RunFolder::~RunFolder() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void RunFolder::Finish(const std::string& outcome) {
  const std::vector<std::string> files = Minus(ListFiles(dir_), kept_);
  WriteManifest(UtcNow(false), outcome, &files);
}

void RunFolder::WriteManifest(const std::string& ended, const std::string& outcome,
                              const std::vector<std::string>* files) const {
  nlohmann::ordered_json j;
  j["wingman_run"] = 1;
  j["command"] = request_.command;
  j["arguments"] = request_.arguments;
  j["version"] = WINGMAN_VERSION;
  if (std::string(WINGMAN_GIT_COMMIT) == "unknown")
    j["commit"] = nullptr;
  else
    j["commit"] = WINGMAN_GIT_COMMIT;
  j["pid"] = static_cast<long>(::getpid());
  j["started"] = started_;
  j["resumed"] = continued_;
  j["ended"] = ended.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(ended);
  j["outcome"] = outcome.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(outcome);
  j["kept"] = kept_;
  j["files"] = files != nullptr ? nlohmann::ordered_json(*files) : nlohmann::ordered_json(nullptr);
  WriteFileAtomically(dir_ / kManifestFileName, j.dump(2) + "\n");
}

fs::path MoveFolderAside(const fs::path& dir) {
  const fs::path aside = MakeAsideFolder(dir);  // empty: a directory may be renamed onto it
  std::error_code ec;
  fs::rename(dir, aside, ec);
  if (ec) {
    fs::remove(aside);
    throw std::runtime_error(fmt::format("cannot move {} aside to {}: {}", dir.string(), aside.string(), ec.message()));
  }
  return aside;
}

}  // namespace wingman::io
