// libFuzzer target: whole model-file loads, as `simulate --red pursuit:FILE` does
// them. The bytes are written to a file and loaded with every check
// (rl::InspectModel); the load must return or throw ModelError, never crash or
// hang. Only this driver is clang-instrumented (the GCC-built loader is not), so
// libFuzzer mutates the seed corpus without coverage feedback: a blind fuzzer of
// the loader, beside the guided one of the readers (model_fuzz.cc). Run on
// LibTorch archives it found a segfault inside LibTorch (fuzz/regressions/model_load/),
// which is why model files are now Wingman weights files.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "rl/model_inspect.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file =
      (std::filesystem::exists("/dev/shm") ? std::filesystem::path("/dev/shm")
                                           : std::filesystem::temp_directory_path()) /
      ("wingman_model_load_fuzz_" + std::to_string(::getpid()) + ".pt");
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const wingman::rl::ModelInfo info = wingman::rl::InspectModel(file);
    if (info.hidden.empty() || info.hidden.size() > wingman::rl::kMaxHiddenLayers) __builtin_trap();
  } catch (const wingman::rl::ModelError&) {
  }
  return 0;
}
