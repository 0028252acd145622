#include "rl/model_file.h"

#include "rl/model_archive.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

namespace wingman::rl {
namespace {

namespace fs = std::filesystem;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

ModelInfo Paper() { return ModelInfo{"pursuit", {512, 1024, 512}, 13, 15}; }

TEST(ModelFile, TheDeclaredNetworkIsCheckedBeforeAnythingIsAllocated) {
  EXPECT_EQ(ErrorOf([] { CheckModelInfo(Paper(), 13, 15, "m.pt"); }), "");
  ModelInfo wide = Paper();
  wide.hidden = {1000000000};
  EXPECT_NE(ErrorOf([&] { CheckModelInfo(wide, 13, 15, "m.pt"); }).find("widths from 1 to 4096"), std::string::npos);
  ModelInfo deep = Paper();
  deep.hidden.assign(9, 64);
  EXPECT_NE(ErrorOf([&] { CheckModelInfo(deep, 13, 15, "m.pt"); }).find("expected 1 to 8"), std::string::npos);
  ModelInfo none = Paper();
  none.hidden.clear();
  EXPECT_NE(ErrorOf([&] { CheckModelInfo(none, 13, 15, "m.pt"); }), "");
  ModelInfo zero = Paper();
  zero.hidden = {64, 0};
  EXPECT_NE(ErrorOf([&] { CheckModelInfo(zero, 13, 15, "m.pt"); }), "");
  ModelInfo outputs = Paper();
  outputs.actions = 16;  // argmax could index past the action table
  EXPECT_NE(ErrorOf([&] { CheckModelInfo(outputs, 13, 15, "m.pt"); }).find("expected 13 to 15"), std::string::npos);
  ModelInfo role = Paper();
  role.role = "spy";
  EXPECT_NE(ErrorOf([&] { CheckModelInfo(role, 13, 15, "m.pt"); }).find("expected pursuit or bait"), std::string::npos);
}

TEST(ModelFile, OnlyRegularFilesOfBoundedSizeAreOpened) {
  EXPECT_NE(ErrorOf([] { CheckModelFile("/nonexistent.pt"); }).find("not found"), std::string::npos);
  EXPECT_NE(ErrorOf([] { CheckModelFile("/dev/zero"); }).find("not a regular file"), std::string::npos);
  const fs::path fifo = fs::temp_directory_path() / ("wingman_fifo_" + std::to_string(::getpid()));
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(ErrorOf([&] { CheckModelFile(fifo); }).find("not a regular file"), std::string::npos);
  fs::remove(fifo);
  const fs::path file = fs::temp_directory_path() / ("wingman_model_" + std::to_string(::getpid()) + ".pt");
  std::ofstream(file) << "x";
  EXPECT_EQ(ErrorOf([&] { CheckModelFile(file); }), "");
  fs::remove(file);
}

std::string TinyModel() {
  std::ifstream in(fs::path(WINGMAN_SOURCE_DIR) / "fuzz" / "corpus" / "model" / "tiny.pt", std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ModelArchive, AcceptsAModelAsTrainWritesIt) {
  const std::string bytes = TinyModel();
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(ErrorOf([&] { CheckModelArchive(bytes, "tiny.pt"); }), "");
}

TEST(ModelArchive, RefusesCutPaddedAndForeignFiles) {
  const std::string bytes = TinyModel();
  const std::string cut = bytes.substr(0, bytes.size() - 7);
  EXPECT_NE(ErrorOf([&] { CheckModelArchive(cut, "cut.pt"); }).find("no zip directory at its end"), std::string::npos);
  const std::string head_cut = bytes.substr(100);  // every offset now points 100 bytes off
  EXPECT_NE(ErrorOf([&] { CheckModelArchive(head_cut, "head.pt"); }), "");
  EXPECT_NE(ErrorOf([&] { CheckModelArchive(bytes + "garbage", "padded.pt"); }), "");
  EXPECT_NE(ErrorOf([&] { CheckModelArchive("not a model", "junk.pt"); }).find("too short"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { CheckModelArchive(std::string(4096, '\0'), "zeros.pt"); }), "");
  // a record whose size claims more than the file holds
  std::string lying = bytes;
  const std::size_t dir = lying.find("PK\x01\x02");
  ASSERT_NE(dir, std::string::npos);
  lying[dir + 20] = lying[dir + 24] = '\xff';
  lying[dir + 21] = lying[dir + 25] = '\x7f';
  EXPECT_NE(ErrorOf([&] { CheckModelArchive(lying, "lying.pt"); }).find("outside the file"), std::string::npos)
      << ErrorOf([&] { CheckModelArchive(lying, "lying.pt"); });
}

}  // namespace
}  // namespace wingman::rl
