// What the ranks of a data-parallel training stage agree on, in step, before each
// update: whether to stop (an interrupt on any rank), how their replay shards
// weigh in the batch (the importance weights are normalised over the whole job's
// batch), and the episodes that finished on each rank, shipped to rank 0, which
// writes metrics.csv. And a check that the ranks' weights are still identical.
// No LibTorch.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dist/communicator.h"
#include "rl/rate_limiter.h"
#include "rl/replay.h"

namespace wingman::rl {

struct UpdateRound {
  bool stop = false;                    // some rank was interrupted: every rank stops before this update
  std::optional<ShardedReplay> shards;  // this rank's shard within the job's replay (none: one process's whole replay)
  std::vector<EpisodeRecord> episodes;  // rank 0: every rank's episodes since the last round, by step
};

/// One round (a collective: every rank calls it before each update). `pending`
/// (this rank's finished episodes) is handed over and cleared; `batch_fraction`
/// is this rank's share of the batch.
UpdateRound AgreeOnUpdate(dist::Communicator& comm, bool interrupted, const ReplayBuffer& replay, double batch_fraction,
                          std::vector<EpisodeRecord>& pending);

/// Every rank's `pending` episodes on rank 0, ordered by step (a collective).
std::vector<EpisodeRecord> GatherEpisodes(dist::Communicator& comm, std::vector<EpisodeRecord>& pending);

/// Throws std::runtime_error naming the ranks when their weights' checksums
/// differ after `updates` updates (a collective).
void CheckInStep(dist::Communicator& comm, std::uint64_t checksum, std::int64_t updates);

/// Episodes as gathered bytes, and back (bit-exact).
std::string PackEpisodes(const std::vector<EpisodeRecord>& episodes);
std::vector<EpisodeRecord> UnpackEpisodes(const std::string& bytes);

}  // namespace wingman::rl
