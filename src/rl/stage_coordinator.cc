#include "rl/stage_coordinator.h"

namespace wingman::rl {

std::unique_ptr<StageCoordinator> MakeCoordinator(dist::Communicator& comm, double batch_fraction) {
  if (comm.size() == 1) return std::make_unique<LocalCoordinator>();
  return std::make_unique<DataParallelCoordinator>(comm, batch_fraction);
}

std::vector<EpisodeRecord> LocalCoordinator::Finished(std::deque<EpisodeRecord>& finished) {
  std::vector<EpisodeRecord> now(finished.begin(), finished.end());
  finished.clear();
  return now;
}

UpdateRound LocalCoordinator::BeforeUpdate(bool interrupted, const ReplayBuffer&) {
  UpdateRound round;
  round.stop = interrupted;
  return round;
}

std::vector<EpisodeRecord> DataParallelCoordinator::Finished(std::deque<EpisodeRecord>& finished) {
  pending_.insert(pending_.end(), finished.begin(), finished.end());
  finished.clear();
  return {};
}

UpdateRound DataParallelCoordinator::BeforeUpdate(bool interrupted, const ReplayBuffer& replay) {
  return AgreeOnUpdate(comm_, interrupted, replay, fraction_, pending_);
}

void DataParallelCoordinator::CheckInStep(const std::function<std::uint64_t()>& weights_checksum,
                                          std::int64_t updates) {
  rl::CheckInStep(comm_, weights_checksum(), updates);
}

std::vector<EpisodeRecord> DataParallelCoordinator::Drain() { return GatherEpisodes(comm_, pending_); }

}  // namespace wingman::rl
