#include "io/atomic_file.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

namespace wingman::io {
namespace {

namespace fs = std::filesystem;

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("wingman-atomic-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string Read(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  fs::path dir_;
};

TEST_F(AtomicFileTest, WritesAndReplacesContentsLeavingNoTemporaryFiles) {
  const fs::path file = dir_ / "out.txt";
  WriteFileAtomically(file, "first version, longer than the second\n");
  EXPECT_EQ(Read(file), "first version, longer than the second\n");
  WriteFileAtomically(file, std::string("second\0binary", 13));
  EXPECT_EQ(Read(file), std::string("second\0binary", 13));
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST_F(AtomicFileTest, WritesEmptyFile) {
  const fs::path file = dir_ / "empty.txt";
  WriteFileAtomically(file, "");
  ASSERT_TRUE(fs::exists(file));
  EXPECT_EQ(fs::file_size(file), 0u);
}

TEST_F(AtomicFileTest, MissingDirectoryThrowsNamingThePathAndTheOsError) {
  const fs::path file = dir_ / "no_such_dir" / "out.txt";
  try {
    WriteFileAtomically(file, "x");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(file));
}

TEST_F(AtomicFileTest, DirectoryInTheWayThrowsAndLeavesNoTemporary) {
  const fs::path target = dir_ / "taken";
  fs::create_directory(target);
  EXPECT_THROW(WriteFileAtomically(target, "x"), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(target));
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 1);  // the temporary file was removed
}

TEST_F(AtomicFileTest, EnsureDirectoryCreatesNestedAndAcceptsExisting) {
  const fs::path nested = dir_ / "a" / "b" / "c";
  EnsureDirectory(nested);
  EXPECT_TRUE(fs::is_directory(nested));
  EXPECT_NO_THROW(EnsureDirectory(nested));
}

TEST_F(AtomicFileTest, EnsureDirectoryRejectsAFile) {
  const fs::path file = dir_ / "plain";
  WriteFileAtomically(file, "x");
  try {
    EnsureDirectory(file);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find("not a directory"), std::string::npos) << what;
  }
  EXPECT_THROW(EnsureDirectory(file / "below"), std::runtime_error);
}

}  // namespace
}  // namespace wingman::io
