// A training stage's files on disk, and what keeps them honest across a kill:
// the checkpoint directory's crash recovery, metrics.csv cut back to the
// checkpoint, and a digest of the settings a checkpoint was written under.
// No LibTorch: the trainer writes the tensors, this module the bookkeeping.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace wingman::rl {

/// The header line of metrics.csv (one row per finished episode).
inline constexpr std::string_view kMetricsHeader = "step,episode,env,episode_reward,outcome,epsilon,loss,wall_s";

/// The 64-bit FNV-1a hash of `text`: stable across builds and platforms.
std::uint64_t Fnv1a64(std::string_view text);

/// Fnv1a64 as 16 hex digits (of the effective settings' TOML: a checkpoint
/// resumes only under the settings it was written with).
std::string Digest(std::string_view text);

/// The checkpoint directory of a stage written to `out` (out/checkpoint),
/// recovering from a kill between the two renames of a checkpoint swap: when
/// out/checkpoint is missing but out/checkpoint.old is whole, the old one is
/// put back. Returns out/checkpoint (which may not exist: no checkpoint yet).
std::filesystem::path RecoverCheckpoint(const std::filesystem::path& out);

/// Rewrites `csv` (atomically) with its header and its first `episodes` rows, so
/// that the file agrees with a checkpoint taken after that many episodes; a row
/// cut short by a kill is dropped. Throws std::runtime_error when the file has
/// fewer whole rows than that or another header.
void TruncateMetrics(const std::filesystem::path& csv, std::int64_t episodes);

}  // namespace wingman::rl
