#include "rl/model_file.h"

#include <fstream>
#include <system_error>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "sim/observation.h"

namespace wingman::rl {

namespace fs = std::filesystem;

void CheckModelFile(const fs::path& file, const char* what) {
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (ec || !fs::exists(status))
    throw ModelError(
        fmt::format("{}: {} not found (expected a .pt file written by wingman train)", file.string(), what));
  if (!fs::is_regular_file(status))
    throw ModelError(
        fmt::format("{}: not a regular file (expected a .pt {} written by wingman train)", file.string(), what));
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec || size > kMaxModelFileBytes) {
    throw ModelError(fmt::format("{}: {} bytes is too large for a {} (expected at most {})", file.string(), size, what,
                                 kMaxModelFileBytes));
  }
}

std::string ReadModelFile(const fs::path& file, const char* what) {
  CheckModelFile(file, what);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ModelError(fmt::format("{}: cannot open the {}", file.string(), what));
  std::string bytes(static_cast<std::size_t>(fs::file_size(file)), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return bytes;
}

void CheckModelInfo(const ModelInfo& info, std::int64_t inputs, std::int64_t actions, const fs::path& origin) {
  if (info.role != "pursuit" && info.role != "bait")
    throw ModelError(fmt::format("{}: declares the role '{}' (expected pursuit or bait)", origin.string(), info.role));
  if (inputs == kAnyObservationPreset) {
    if (!sim::PresetOfSize(info.inputs).has_value() || info.actions != actions) {
      throw ModelError(fmt::format("{}: the model maps {} observations to {} actions; expected {} to {}",
                                   origin.string(), info.inputs, info.actions, sim::ObservationPresetList(true),
                                   actions));
    }
  } else if (info.inputs != inputs || info.actions != actions) {
    throw ModelError(fmt::format("{}: the model maps {} observations to {} actions; expected {} to {}", origin.string(),
                                 info.inputs, info.actions, inputs, actions));
  }
  if (info.hidden.empty() || info.hidden.size() > kMaxHiddenLayers) {
    throw ModelError(fmt::format("{}: declares {} hidden layers (expected 1 to {})", origin.string(),
                                 info.hidden.size(), kMaxHiddenLayers));
  }
  for (std::int64_t width : info.hidden) {
    if (width < 1 || width > kMaxLayerWidth) {
      throw ModelError(fmt::format("{}: declares hidden layers {} (expected widths from 1 to {})", origin.string(),
                                   fmt::join(info.hidden, ","), kMaxLayerWidth));
    }
  }
}

}  // namespace wingman::rl
