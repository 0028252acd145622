// A training stage's files on disk, and what keeps them honest across a kill:
// the checkpoint directory's crash recovery, metrics.csv cut back to the
// checkpoint, and a digest of the settings a checkpoint was written under; the
// metrics.csv schema, written by the trainer and read by `compare`.
// No LibTorch: the trainer writes the tensors, this module the bookkeeping.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rl/rate_limiter.h"

namespace wingman::rl {

/// The header line of metrics.csv (one row per finished episode).
inline constexpr std::string_view kMetricsHeader = "step,episode,env,episode_reward,outcome,epsilon,loss,wall_s";

/// Appends metrics.csv rows as episodes finish.
class MetricsWriter {
 public:
  /// `append`: continue the file (a resumed stage); else start it with the header.
  MetricsWriter(const std::filesystem::path& csv, bool append);
  /// One row: the episode (its `episode` number from 1), the last loss and the wall time.
  void Write(const EpisodeRecord& record, std::int64_t episode, double loss, double wall_s);
  /// Everything written is on disk; throws std::runtime_error when it could not be.
  void Flush();

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

/// One finished episode as metrics.csv records it.
struct EpisodePoint {
  double step = 0.0;
  double reward = 0.0;
  double wall_s = 0.0;
  bool won = false;
  double epsilon = 0.0;
};
/// Every row of a stage's metrics.csv; throws std::runtime_error for a file that
/// cannot be read, has another header, or a row that is not one of its rows.
std::vector<EpisodePoint> ReadMetrics(const std::filesystem::path& metrics_csv);
/// Mean episode reward over the last `window` episodes, against steps or wall time.
std::vector<std::pair<double, double>> MovingAverage(const std::vector<EpisodePoint>& points, bool by_wall, int window);

/// One model a stage saved on its way (schedule.snapshot_every_steps).
struct SnapshotRow {
  std::int64_t env_steps = 0, updates = 0;
  double wall_s = 0.0;
  std::filesystem::path file;  // out/snapshots/model-<env steps>.pt
};

/// The models a stage saves on its way, for learning curves: the weights as
/// out/snapshots/model-<env steps>.pt, each recorded in out/snapshots.csv
/// (env_steps,updates,wall_s,file) once written. A resumed stage keeps the rows
/// up to its checkpoint (later ones came after it and are taken again); the next
/// falls due a period after the last one kept.
class SnapshotLog {
 public:
  SnapshotLog(std::filesystem::path out, std::int64_t every_steps, std::int64_t start_steps, bool resumed);
  bool Due(std::int64_t env_steps) const { return every_ > 0 && env_steps >= next_; }
  /// Saves a model through `save(file)` and records it; the next is due a period on.
  void Take(std::int64_t env_steps, std::int64_t updates, double wall_s,
            const std::function<void(const std::filesystem::path&)>& save);
  /// The last snapshot's env steps (-1: none yet).
  std::int64_t last() const { return last_; }

 private:
  std::filesystem::path out_;
  std::int64_t every_, next_, last_ = -1;
  std::vector<SnapshotRow> rows_;

  void WriteCsv() const;
};

/// The rows of a snapshots.csv; throws std::runtime_error for a file that cannot
/// be read, has another header, or a row that is not one of its rows.
std::vector<SnapshotRow> ReadSnapshots(const std::filesystem::path& csv);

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

/// Writes a checkpoint into out/checkpoint without ever leaving none: a complete
/// out/checkpoint.tmp (the weights by `save_weights`, state.json, config.toml) is
/// swapped in by two renames, and RecoverCheckpoint repairs a kill between them.
/// A write that fails throws std::runtime_error and leaves out/checkpoint as it was.
void WriteCheckpoint(const std::filesystem::path& out,
                     const std::function<void(const std::filesystem::path&)>& save_weights,
                     const std::string& state_json, const std::string& settings_toml);

/// Where a stage continues from: nothing (a fresh start) or its checkpoint.
struct ResumePoint {
  bool resumed = false;
  std::int64_t env_steps = 0, episodes = 0;
  double wall_s = 0.0;
};

/// Resumes stage `stage_name` from out/checkpoint when it is of that stage, of
/// `expected_hidden` layers and written under settings `digest` (older checkpoints
/// without a digest: a warning), with counters in range; `load` then reads the
/// weights and sets the update count, and metrics.csv is cut back to the checkpoint.
/// A stage never started starts (no checkpoint, no metrics). Throws ModelError
/// naming the file and what was expected otherwise. A checkpoint whose digest
/// differs still resumes when `reread_digest`, given the checkpoint's config.toml,
/// finds the same digest: settings written by an older binary (with fewer keys, or
/// other comments), read as this binary reads them, that are these settings.
ResumePoint Resume(const std::filesystem::path& out, const std::string& stage_name, std::int64_t stage_env_steps,
                   const std::string& digest, const std::string& expected_hidden,
                   const std::function<void(const std::filesystem::path&, std::int64_t)>& load,
                   const std::function<std::string(const std::string& settings_toml)>& reread_digest = {});

/// Rewrites `csv` (atomically) with its header and its first `episodes` rows, so
/// that the file agrees with a checkpoint taken after that many episodes; a row
/// cut short by a kill is dropped. Throws std::runtime_error when the file has
/// fewer whole rows than that or another header.
void TruncateMetrics(const std::filesystem::path& csv, std::int64_t episodes);

}  // namespace wingman::rl
