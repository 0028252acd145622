// libFuzzer target: model and checkpoint files as bytes. The weights-file reader
// (model files) and the container check run before LibTorch sees a checkpoint
// must accept a file or throw ModelError — never crash, read out of bounds or
// hang. (LibTorch cannot be built with clang 14 in C++20 here.)
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "rl/model_archive.h"
#include "rl/model_file.h"
#include "rl/weights_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    wingman::rl::CheckModelArchive(bytes, "fuzz.pt");  // checkpoints: LibTorch archives
  } catch (const wingman::rl::ModelError&) {
  }
  try {
    // model files, as every load reads them: either observation preset's width
    const wingman::rl::Weights w = wingman::rl::DecodeWeights(bytes, wingman::rl::kAnyObservationPreset, 15, "fuzz.pt");
    if (w.info.hidden.empty() || w.info.hidden.size() > wingman::rl::kMaxHiddenLayers) __builtin_trap();
    if (w.info.inputs != 13 && w.info.inputs != 33) __builtin_trap();
  } catch (const wingman::rl::ModelError&) {
  }
  return 0;
}
