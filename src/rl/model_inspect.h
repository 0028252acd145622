// Loading a model file with every check, from code that includes no LibTorch
// header (the model-loading fuzz target, which clang builds while LibTorch's
// headers need GCC here). Defined by wingman::rl (src/rl/learner.cc).
#pragma once

#include <filesystem>

#include "rl/model_file.h"

namespace wingman::rl {

/// Loads `file` as LoadModel does — format, description, sizes, finiteness, digest —
/// and returns its description; throws ModelError naming what is wrong.
ModelInfo InspectModel(const std::filesystem::path& file);

}  // namespace wingman::rl
