// Wingman's own model-file format: what a trained policy is, and its weights as
// plain float32 arrays, read without LibTorch. A LibTorch archive is code (its
// reader unpickles and parses TorchScript, and a damaged one can crash it:
// fuzz/regressions/model_load/); a weights file is data, checked field by field before any
// allocation that its declared sizes ask for.
//
// Layout, little-endian: "WINGMANW", u32 version (1), u32 role length, role bytes,
// i64 inputs, i64 actions, u32 hidden layers, i64 width each, then for each
// linear layer its weight [out x in] row-major and its bias [out] as float32,
// then the u64 FNV-1a digest of every byte before it. Version 2 adds, after the
// weights, u32 provenance length and the provenance (JSON text, rl/provenance.h):
// where the weights came from. A file without provenance is written as version 1.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rl/model_file.h"

namespace wingman::rl {

inline constexpr std::string_view kWeightsMagic = "WINGMANW";

/// A policy network's description and its parameters: per linear layer
/// (inputs -> hidden... -> actions) the weight and then the bias.
struct Weights {
  ModelInfo info;
  std::vector<std::vector<float>> tensors;
  std::string provenance;  // JSON text; empty: none (a version-1 file)
};

/// The largest provenance a weights file holds, bytes.
inline constexpr std::size_t kMaxProvenanceBytes = std::size_t{4} << 20;

/// The bytes of a weights file. Throws ModelError when the tensors do not match the description.
std::string EncodeWeights(const Weights& weights);

/// Parses a weights file; throws ModelError naming `origin` and what is wrong
/// (not this format, a bad description — CheckModelInfo against `inputs` and
/// `actions` — sizes that do not add up, a non-finite weight, a wrong digest).
Weights DecodeWeights(std::string_view bytes, std::int64_t inputs, std::int64_t actions, const std::string& origin);

/// True when `bytes` starts like a weights file.
bool LooksLikeWeights(std::string_view bytes);
/// Reads and decodes the model file `file` of a policy with `inputs` observations
/// and `actions` actions; throws ModelError with one line naming the file and
/// what was expected (missing, not a Wingman model, wrong sizes).
Weights LoadWeights(const std::filesystem::path& file, std::int64_t inputs, std::int64_t actions);

}  // namespace wingman::rl
