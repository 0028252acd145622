#include "io/run_folder.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

extern char** environ;

namespace wingman::io {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("wingman_run_folder_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  for (const auto& entry : fs::directory_iterator(fs::temp_directory_path()))
    if (entry.path().filename().string().rfind(dir.filename().string() + ".old-", 0) == 0) fs::remove_all(entry.path());
  return dir;
}

void Write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

std::string Read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json Manifest(const fs::path& dir) { return nlohmann::json::parse(Read(dir / kManifestFileName)); }

RunRequest Request(const std::string& command, bool resume = false, bool force = false) {
  return {command, {command, "--out", "x"}, command == "train" || command == "compare", resume, force};
}

// The message of the error `claim` throws as `E` ("" when it throws none).
template <typename E, typename F>
std::string ErrorOf(F claim) {
  try {
    claim();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

// The sibling folders --force made for `dir`.
std::vector<fs::path> Asides(const fs::path& dir) {
  std::vector<fs::path> found;
  for (const auto& entry : fs::directory_iterator(dir.parent_path()))
    if (entry.path().filename().string().rfind(dir.filename().string() + ".old-", 0) == 0)
      found.push_back(entry.path());
  return found;
}

TEST(RunFolder, AFreshFolderGetsALockWithThePidAndAManifest) {
  const fs::path dir = FreshDir("fresh");
  {
    RunFolder folder = RunFolder::Claim(dir, Request("eval"));
    EXPECT_EQ(Read(dir / kLockFileName), std::to_string(::getpid()) + "\n");
    nlohmann::json m = Manifest(dir);
    EXPECT_EQ(m["command"], "eval");
    EXPECT_EQ(m["arguments"], nlohmann::json({"eval", "--out", "x"}));
    EXPECT_EQ(m["pid"], ::getpid());
    EXPECT_TRUE(m["files"].is_null());
    EXPECT_TRUE(m["ended"].is_null());
    EXPECT_FALSE(m["version"].get<std::string>().empty());
    Write(dir / "winrates.json", "{}");
    Write(dir / "1v1" / "replay.acmi", "x");
    folder.Finish("finished");
    m = Manifest(dir);
    EXPECT_EQ(m["outcome"], "finished");
    EXPECT_EQ(m["files"], nlohmann::json({"1v1/replay.acmi", "winrates.json"}));
    EXPECT_FALSE(m["ended"].is_null());
  }
  fs::remove_all(dir);
}

TEST(RunFolder, ALockedFolderIsRefusedWithTheHoldersPid) {
  const fs::path dir = FreshDir("locked");
  {
    RunFolder first = RunFolder::Claim(dir, Request("train"));
    Write(dir / "metrics.csv", "rows");
    const std::string error = ErrorOf<FolderLockedError>([&] { RunFolder::Claim(dir, Request("train", true)); });
    EXPECT_NE(error.find(dir.string() + " is in use by another Wingman run (pid " + std::to_string(::getpid()) + ","),
              std::string::npos)
        << error;
    EXPECT_EQ(Read(dir / "metrics.csv"), "rows");  // nothing touched
    EXPECT_EQ(Manifest(dir)["command"], "train");
  }
  // the lock goes with its holder
  EXPECT_NO_THROW(RunFolder::Claim(dir, Request("train", true)));
  fs::remove_all(dir);
}

TEST(RunFolder, TheLockGoesWhenItsProcessIsKilled) {
  const fs::path dir = FreshDir("killed");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(ready[0]);
    try {
      RunFolder folder = RunFolder::Claim(dir, Request("simulate"));
      (void)!::write(ready[1], "y", 1);
      ::pause();
    } catch (...) {
    }
    ::_exit(1);
  }
  ::close(ready[1]);
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  ::close(ready[0]);
  const std::string error = ErrorOf<FolderLockedError>([&] { RunFolder::Claim(dir, Request("simulate")); });
  EXPECT_NE(error.find("(pid " + std::to_string(child) + ","), std::string::npos) << error;
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  EXPECT_NO_THROW(RunFolder::Claim(dir, Request("simulate")));
  fs::remove_all(dir);
}

TEST(RunFolder, AChildProcessDoesNotHoldTheLock) {
  // a child started while the lock is held (gnuplot, say) outlives the run: the lock is close-on-exec
  const fs::path dir = FreshDir("child");
  pid_t child = -1;
  {
    RunFolder folder = RunFolder::Claim(dir, Request("eval"));
    char sleep_path[] = "/bin/sleep", seconds[] = "30";
    char* argv[] = {sleep_path, seconds, nullptr};
    ASSERT_EQ(::posix_spawn(&child, "/bin/sleep", nullptr, nullptr, argv, environ), 0);
  }
  EXPECT_NO_THROW(RunFolder::Claim(dir, Request("eval")));
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  fs::remove_all(dir);
}

TEST(RunFolder, FilesNoRunRecordedAreRefusedAndLeftAlone) {
  const fs::path dir = FreshDir("foreign");
  Write(dir / "notes.txt", "mine");
  for (const bool force : {false, true}) {
    const std::string error =
        ErrorOf<FolderRefusedError>([&] { RunFolder::Claim(dir, Request("eval", false, force)); });
    EXPECT_NE(error.find("that no Wingman run recorded"), std::string::npos) << error;
  }
  EXPECT_EQ(Read(dir / "notes.txt"), "mine");
  EXPECT_FALSE(fs::exists(dir / kManifestFileName));
  EXPECT_FALSE(fs::exists(dir / kLockFileName));  // not even a lock file is left in it
  EXPECT_TRUE(Asides(dir).empty());
  fs::remove_all(dir);
}

TEST(RunFolder, AnotherCommandsFolderIsRefusedUnlessForcedAside) {
  const fs::path dir = FreshDir("other");
  {
    RunFolder train = RunFolder::Claim(dir, Request("train"));
    Write(dir / "model.pt", "weights");
    Write(dir / "config.toml", "train's");
    train.Finish("finished");
  }
  Write(dir / "notes.txt", "mine");  // the user's, beside the run
  const std::string error = ErrorOf<FolderRefusedError>([&] { RunFolder::Claim(dir, Request("eval")); });
  EXPECT_NE(error.find("holds the output of another command, `wingman train --out x`"), std::string::npos) << error;
  EXPECT_NE(error.find("--force moves its files aside"), std::string::npos) << error;
  EXPECT_EQ(Read(dir / "config.toml"), "train's");
  EXPECT_EQ(Manifest(dir)["command"], "train");

  RunFolder eval = RunFolder::Claim(dir, Request("eval", false, true));
  ASSERT_EQ(Asides(dir).size(), 1u);
  const fs::path aside = Asides(dir).front();
  EXPECT_EQ(eval.moved_aside(), aside);
  EXPECT_EQ(Read(aside / "model.pt"), "weights");
  EXPECT_EQ(nlohmann::json::parse(Read(aside / kManifestFileName))["command"], "train");
  EXPECT_FALSE(fs::exists(dir / "model.pt"));
  EXPECT_EQ(Read(dir / "notes.txt"), "mine");  // not the run's: it stays
  EXPECT_TRUE(fs::exists(dir / kLockFileName));
  EXPECT_EQ(Manifest(dir)["command"], "eval");
  EXPECT_EQ(Manifest(dir)["kept"], nlohmann::json({"notes.txt"}));
  fs::remove_all(dir);
  fs::remove_all(aside);
}

TEST(RunFolder, AStartedTrainingIsContinuedOnlyWithResume) {
  const fs::path dir = FreshDir("training");
  {
    RunFolder train = RunFolder::Claim(dir, Request("train"));
    Write(dir / "checkpoint" / "state.json", "{}");
    Write(dir / "metrics.csv", "rows");
  }  // killed: no Finish
  std::string error = ErrorOf<FolderRefusedError>([&] { RunFolder::Claim(dir, Request("train")); });
  EXPECT_NE(error.find("holds a started training"), std::string::npos) << error;
  EXPECT_NE(error.find("continue it with --resume, or start over with --force"), std::string::npos) << error;
  error = ErrorOf<FolderRefusedError>([&] { RunFolder::Claim(dir, Request("compare", true)); });
  EXPECT_NE(error.find("which --resume cannot continue"), std::string::npos) << error;
  EXPECT_EQ(Read(dir / "metrics.csv"), "rows");
  {
    RunFolder resumed = RunFolder::Claim(dir, Request("train", true));
    EXPECT_TRUE(resumed.continued());
    EXPECT_EQ(Read(dir / "metrics.csv"), "rows");
    Write(dir / "model.pt", "weights");
    resumed.Finish("finished");
  }
  error = ErrorOf<FolderRefusedError>([&] { RunFolder::Claim(dir, Request("train")); });
  EXPECT_NE(error.find("holds a finished training"), std::string::npos) << error;
  {
    RunFolder fresh = RunFolder::Claim(dir, Request("train", false, true));
    ASSERT_EQ(Asides(dir).size(), 1u);
    for (const char* f : {"checkpoint/state.json", "metrics.csv", "model.pt"}) {
      EXPECT_TRUE(fs::exists(Asides(dir).front() / f)) << f;
      EXPECT_FALSE(fs::exists(dir / f)) << f;
    }
    EXPECT_FALSE(fs::exists(dir / "checkpoint"));  // emptied, then removed
  }
  fs::remove_all(Asides(dir).front());
  fs::remove_all(dir);
}

TEST(RunFolder, ATrainingKilledBeforeItsFirstCheckpointIsTakenOver) {
  const fs::path dir = FreshDir("unstarted");
  { RunFolder train = RunFolder::Claim(dir, Request("train")); }
  Write(dir / "checkpoint.tmp" / "online.pt", "half");
  EXPECT_NO_THROW(RunFolder::Claim(dir, Request("train")));
  fs::remove_all(dir);
}

TEST(RunFolder, ARerunReplacesItsOwnEarlierOutputAsAWhole) {
  const fs::path dir = FreshDir("rerun");
  {
    RunFolder eval = RunFolder::Claim(dir, Request("eval"));
    Write(dir / "winrates.json", "old");
    Write(dir / "2v1" / "replay.acmi", "old");
    eval.Finish("finished");
  }
  Write(dir / "notes.txt", "mine");
  RunFolder again = RunFolder::Claim(dir, Request("eval"));
  EXPECT_EQ(again.replaced(), 2u);
  EXPECT_FALSE(fs::exists(dir / "winrates.json"));
  EXPECT_FALSE(fs::exists(dir / "2v1"));  // no stale scenario beside the new ones
  EXPECT_EQ(Read(dir / "notes.txt"), "mine");
  Write(dir / "winrates.json", "new");
  again.Finish("finished");
  EXPECT_EQ(Manifest(dir)["files"], nlohmann::json({"winrates.json"}));
  EXPECT_EQ(Manifest(dir)["kept"], nlohmann::json({"notes.txt"}));
  fs::remove_all(dir);
}

TEST(RunFolder, RunFoldersNestedInsideAreNotItsFiles) {
  const fs::path dir = FreshDir("nested");
  RunFolder train = RunFolder::Claim(dir, Request("train"));
  { RunFolder::Claim(dir / "sim", Request("simulate")).Finish("finished"); }
  Write(dir / "sim" / "summary.json", "{}");
  Write(dir / "model.pt", "weights");
  train.Finish("finished");
  EXPECT_EQ(Manifest(dir)["files"], nlohmann::json({"model.pt"}));
  fs::remove_all(dir);
}

TEST(RunFolder, AManifestNamingFilesOutsideItsFolderIsRefused) {
  const fs::path dir = FreshDir("outside");
  const fs::path victim = dir.string() + "-victim.txt";
  Write(victim, "keep");
  Write(dir / "winrates.json", "x");
  Write(dir / kManifestFileName, R"({"command": "eval", "files": ["../)" + victim.filename().string() + R"("]})");
  const std::string error = ErrorOf<FolderRefusedError>([&] { RunFolder::Claim(dir, Request("eval")); });
  EXPECT_NE(error.find("not a Wingman run manifest"), std::string::npos) << error;
  EXPECT_EQ(Read(victim), "keep");
  Write(dir / kManifestFileName, "{ not json");
  EXPECT_NE(
      ErrorOf<FolderRefusedError>([&] { RunFolder::Claim(dir, Request("eval")); }).find("not a Wingman run manifest"),
      std::string::npos);
  fs::remove_all(dir);
  fs::remove(victim);
}

TEST(RunFolder, ATrainingFromBeforeManifestsResumesButIsNotReplaced) {
  const fs::path dir = FreshDir("legacy");
  Write(dir / "checkpoint" / "state.json", "{}");
  std::string error = ErrorOf<FolderRefusedError>([&] { RunFolder::Claim(dir, Request("train")); });
  EXPECT_NE(error.find("written before manifests: continue it with --resume"), std::string::npos) << error;
  error = ErrorOf<FolderRefusedError>([&] { RunFolder::Claim(dir, Request("train", false, true)); });
  EXPECT_NE(error.find("written before manifests"), std::string::npos) << error;
  EXPECT_NE(
      ErrorOf<FolderRefusedError>([&] { RunFolder::Claim(dir, Request("eval")); }).find("no Wingman run recorded"),
      std::string::npos);
  EXPECT_TRUE(RunFolder::Claim(dir, Request("train", true)).continued());
  EXPECT_TRUE(fs::exists(dir / "checkpoint" / "state.json"));
  fs::remove_all(dir);
}

TEST(MoveFolderAside, RenamesTheWholeFolderToANewSiblingEachTime) {
  const fs::path dir = FreshDir("aside");
  Write(dir / "model.pt", "first");
  Write(dir / "snapshots" / "model-1.pt", "snapshot");
  const fs::path first = MoveFolderAside(dir);
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_EQ(Read(first / "model.pt"), "first");
  EXPECT_EQ(Read(first / "snapshots" / "model-1.pt"), "snapshot");
  Write(dir / "model.pt", "second");  // within the same second: another sibling, nothing replaced
  const fs::path second = MoveFolderAside(dir);
  EXPECT_NE(second, first);
  EXPECT_EQ(Read(second / "model.pt"), "second");
  EXPECT_EQ(Read(first / "model.pt"), "first");
  EXPECT_EQ(Asides(dir).size(), 2u);
  EXPECT_THROW(MoveFolderAside(dir), std::runtime_error);  // nothing there to move
  EXPECT_EQ(Asides(dir).size(), 2u);                       // and no empty sibling left behind
  for (const fs::path& p : Asides(dir)) fs::remove_all(p);
}

}  // namespace
}  // namespace wingman::io
