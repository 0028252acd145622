// A run's claim on its output folder: an advisory lock that one run at a time
// holds, and a manifest (wingman-run.json) saying which command wrote the folder
// and which files, so that no run silently mixes with or replaces another's.
// docs/run-folders.md describes the rules as a user meets them.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace wingman::io {

/// The lock file inside a run folder: it stays when a run's files are replaced.
inline constexpr const char* kLockFileName = ".wingman.lock";
/// The manifest inside a run folder.
inline constexpr const char* kManifestFileName = "wingman-run.json";
/// The exit code of a command whose folder another live run holds (EX_TEMPFAIL).
inline constexpr int kExitFolderLocked = 75;

/// Another live process holds the folder's lock.
class FolderLockedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The folder holds files this run must not write among or replace (another
/// command's run, a training, files no Wingman run recorded); the message names
/// the flag (--resume, --force) that would let it, or says that none does.
class FolderRefusedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Renames `dir` whole to a new sibling DIR.old-<UTC time>[-N] and returns it: one
/// rename, so every file is in one place or the other. Throws std::runtime_error.
std::filesystem::path MoveFolderAside(const std::filesystem::path& dir);

/// What a run asks of its output folder.
struct RunRequest {
  std::string command;                 // "train", "eval", "simulate", "compare"
  std::vector<std::string> arguments;  // the command line after the program name
  /// Training commands (train, compare): an earlier run of the same command that
  /// left a model or a checkpoint is continued only with `resume`, replaced only
  /// with `force`. Other commands replace their own earlier output as a whole.
  bool trains = false;
  bool resume = false;  // --resume: continue the earlier run in the folder
  bool force = false;   // --force: move the earlier run's files aside first
};

/// The folder of one run, locked for as long as this object lives (or the
/// process: the lock is an flock(2) on DIR/.wingman.lock, opened close-on-exec,
/// so child processes do not hold it and a killed run leaves none behind).
class RunFolder {
 public:
  /// Creates `dir` if needed, takes its lock and decides, from its manifest and
  /// files, whether this run may write there; then writes this run's manifest.
  /// Throws FolderLockedError (naming the holder's pid), FolderRefusedError, or
  /// std::runtime_error when the folder cannot be created or read. Nothing in a
  /// folder it refuses is changed.
  static RunFolder Claim(const std::filesystem::path& dir, const RunRequest& request);

  RunFolder(RunFolder&& other) noexcept;
  RunFolder& operator=(RunFolder&& other) noexcept;
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;
  ~RunFolder();

  /// Records in the manifest the end of the run ("finished", "interrupted") and
  /// the files it wrote (every file under the folder but those it found there and
  /// kept, and other runs' folders nested inside it).
  void Finish(const std::string& outcome);

  const std::filesystem::path& dir() const { return dir_; }
  /// Where --force moved the earlier run's files (empty: nothing was moved).
  const std::filesystem::path& moved_aside() const { return moved_aside_; }
  /// How many files of its own earlier output a rerun removed (eval, simulate).
  std::size_t replaced() const { return replaced_; }
  /// Whether an earlier run of the same command is being continued (--resume).
  bool continued() const { return continued_; }

 private:
  RunFolder() = default;
  void WriteManifest(const std::string& ended, const std::string& outcome, const std::vector<std::string>* files) const;

  std::filesystem::path dir_;
  int lock_fd_ = -1;
  RunRequest request_;
  std::string started_;            // UTC, ISO 8601
  std::vector<std::string> kept_;  // files found in the folder that are not this run's
  std::filesystem::path moved_aside_;
  std::size_t replaced_ = 0;
  bool continued_ = false;
};

}  // namespace wingman::io
