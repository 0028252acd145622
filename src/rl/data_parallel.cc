#include "rl/data_parallel.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace wingman::rl {

std::string PackEpisodes(const std::vector<EpisodeRecord>& episodes) {
  dist::Packer p;
  for (const EpisodeRecord& e : episodes) {
    p.Put(static_cast<double>(e.step));
    p.Put(static_cast<double>(e.env));
    p.Put(e.reward);
    p.Put(static_cast<double>(e.outcome));
    p.Put(e.epsilon);
    p.Put(static_cast<double>(e.shield_decisions));
    p.Put(static_cast<double>(e.shield_overrides));
  }
  return p.bytes();
}

std::vector<EpisodeRecord> UnpackEpisodes(const std::string& bytes) {
  std::vector<EpisodeRecord> episodes;
  dist::Unpacker u(bytes);
  while (!u.done()) {
    EpisodeRecord e;
    e.step = static_cast<std::int64_t>(u.Double());
    e.env = static_cast<int>(u.Double());
    e.reward = u.Double();
    e.outcome = static_cast<sim::Outcome>(static_cast<int>(u.Double()));
    e.epsilon = u.Double();
    e.shield_decisions = static_cast<std::int64_t>(u.Double());
    e.shield_overrides = static_cast<std::int64_t>(u.Double());
    episodes.push_back(e);
  }
  return episodes;
}

std::vector<EpisodeRecord> GatherEpisodes(dist::Communicator& comm, std::vector<EpisodeRecord>& pending) {
  const std::vector<std::string> parts = comm.GatherToRoot(PackEpisodes(pending));
  pending.clear();
  std::vector<EpisodeRecord> all;
  for (const std::string& part : parts) {
    const std::vector<EpisodeRecord> some = UnpackEpisodes(part);
    all.insert(all.end(), some.begin(), some.end());
  }
  // by step, then by environment, within the round (a later round may bring a
  // slower rank's episodes of earlier steps)
  std::stable_sort(all.begin(), all.end(), [](const EpisodeRecord& a, const EpisodeRecord& b) {
    return a.step != b.step ? a.step < b.step : a.env < b.env;
  });
  return all;
}

UpdateRound AgreeOnUpdate(dist::Communicator& comm, bool interrupted, const ReplayBuffer& replay, double batch_fraction,
                          std::vector<EpisodeRecord>& pending) {
  const double mine[] = {interrupted ? 1.0 : 0.0, static_cast<double>(replay.size()),
                         batch_fraction * replay.MinProbability(),
                         static_cast<double>(pending.size())};  // size: empty shards have no P_min
  constexpr std::size_t kFields = std::size(mine);
  const std::vector<double> all = comm.Allgather(mine);
  UpdateRound round;
  ShardedReplay& shards = round.shards.emplace();
  shards.batch_fraction = batch_fraction;
  shards.min_probability = std::numeric_limits<double>::infinity();
  double episodes = 0.0;
  for (std::size_t r = 0; r < all.size() / kFields; ++r) {
    const double* f = all.data() + r * kFields;
    round.stop = round.stop || f[0] != 0.0;
    if (f[1] > 0.0) shards.min_probability = std::min(shards.min_probability, f[2]);
    episodes += f[3];
  }
  if (episodes > 0.0) round.episodes = GatherEpisodes(comm, pending);  // every rank saw the same count
  return round;
}

void CheckInStep(dist::Communicator& comm, std::uint64_t checksum, std::int64_t updates) {
  // a 64-bit checksum as two 32-bit halves, each exact in a double
  const double mine[] = {static_cast<double>(checksum >> 32), static_cast<double>(checksum & 0xffffffffu)};
  const std::vector<double> all = comm.Allgather(mine);
  for (int r = 1; r < comm.size(); ++r) {
    if (all[2 * r] != all[0] || all[2 * r + 1] != all[1])
      throw std::runtime_error(
          fmt::format("after {} updates rank {}'s weights differ from rank 0's (the data-parallel "
                      "learners left step; expected identical weights on every rank)",
                      updates, r));
  }
}

}  // namespace wingman::rl
