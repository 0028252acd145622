// Where a trained model came from, kept inside its weights file (version 2): the
// commit that trained it, the effective settings (TOML) and their digest, the
// training seed, the stage with its steps and wall time, and the models it
// started from (their digests and, nested, their own provenance), so that the
// whole chain from random weights can be read from the last file. No LibTorch.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "rl/weights_file.h"

namespace wingman::rl {

/// The commit this binary was built from (CMake's configure step; "unknown" outside git).
const char* BuildCommit();

/// One stage's provenance as a JSON object (its keys in a fixed order).
struct StageProvenance {
  std::string stage;
  std::string settings_toml;
  std::string settings_digest;
  std::int64_t seed = 0;
  std::int64_t env_steps = 0, updates = 0, episodes = 0;
  double wall_s = 0.0;
  int ranks = 1;
  std::string platform;  // ComputePlatform::Describe() of the training (empty: none, e.g. `model init`)
  std::filesystem::path init_model, partner_model;  // empty: none (random weights; no partner)
};

/// The digest of the weights alone (their float bytes in order), which two
/// bit-identical trainings share though their files' provenance differs.
std::string WeightsDigest(const Weights& weights);

/// The JSON text stored in the model file: the stage, the commit, and for each
/// model it started from the file's digest (Digest of its bytes) and its own
/// provenance (null when it has none).
std::string ProvenanceJson(const StageProvenance& p);

/// A model file's provenance (null when it has none); throws ModelError for a
/// file that is not a model or whose provenance is not valid JSON.
nlohmann::json ReadProvenance(const std::filesystem::path& model_file);

/// What `wingman model info` prints: the file's role and sizes, then each stage of
/// its chain from the first (commit, seed, settings digest, steps, wall time, parent).
std::string DescribeModel(const std::filesystem::path& model_file);

}  // namespace wingman::rl
