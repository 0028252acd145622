// libFuzzer target: model files as bytes. The container check that runs before
// LibTorch sees a file must accept it or throw ModelError — never crash, read
// out of bounds or hang. (LibTorch itself cannot be built with clang 14 in
// C++20 here; the loads after the check are covered by tests/rl/learner_test.cc.)
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "rl/model_archive.h"
#include "rl/model_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    wingman::rl::CheckModelArchive(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.pt");
  } catch (const wingman::rl::ModelError&) {
  }
  return 0;
}
