// What a trained model file is, without LibTorch: its description and its errors.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace wingman::rl {

/// A bad model or checkpoint file: missing, not Wingman's, or not matching.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A trained policy file holds the network's weights plus what it is, so that
/// loading can check it against what the caller expects.
struct ModelInfo {
  std::string role;  // "pursuit" or "bait"
  std::vector<std::int64_t> hidden;
  std::int64_t inputs = 0;
  std::int64_t actions = 0;
};

/// What a model file may declare before anything is allocated for it (a tiny
/// file must not be able to ask for a layer 10^9 wide).
inline constexpr std::size_t kMaxHiddenLayers = 8;
inline constexpr std::int64_t kMaxLayerWidth = 4096;
/// The largest model or checkpoint file read, bytes (the paper network is 4.3 MB,
/// its checkpoint with Adam's moments 13 MB; 8 layers of 4096 would be 0.5 GB).
inline constexpr std::uintmax_t kMaxModelFileBytes = std::uintmax_t{1} << 30;

/// Throws ModelError unless `file` is a regular file of at most kMaxModelFileBytes
/// (a FIFO would block the loader, /dev/zero fill memory). `what` names the kind.
void CheckModelFile(const std::filesystem::path& file, const char* what = "model file");

/// CheckModelFile, then the whole file's bytes (read once: what is checked is
/// what is loaded).
std::string ReadModelFile(const std::filesystem::path& file, const char* what = "model file");

/// `inputs` of CheckModelInfo and LoadWeights: any observation preset's width
/// (13 paper, 33 extended); the model's width then says which it observes.
inline constexpr std::int64_t kAnyObservationPreset = -1;

/// Throws ModelError unless the declared role is pursuit or bait, the inputs and
/// outputs are `inputs` (or kAnyObservationPreset) and `actions`, and the hidden
/// layers are within the limits.
void CheckModelInfo(const ModelInfo& info, std::int64_t inputs, std::int64_t actions,
                    const std::filesystem::path& origin);

}  // namespace wingman::rl
