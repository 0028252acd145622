// How the learner's loop of a training stage meets the job's other ranks: one
// process has nothing to agree on (LocalCoordinator); the ranks of a
// data-parallel job agree before every update on whether to stop and how their
// replay shards weigh in the batch, hand their finished episodes to rank 0, and
// check that their weights stay identical (DataParallelCoordinator, over
// rl/data_parallel's collectives). The loop calls the same methods either way,
// so it holds no branch on the kind of job. No LibTorch.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <vector>

#include "dist/communicator.h"
#include "rl/data_parallel.h"
#include "rl/rate_limiter.h"
#include "rl/replay.h"

namespace wingman::rl {

class StageCoordinator {
 public:
  virtual ~StageCoordinator() = default;
  /// Whether this process writes the stage's files (rank 0; one process).
  virtual bool root() const = 0;
  virtual int ranks() const = 0;
  /// The interrupt the rate limiter stops the actor on: this process's own, or
  /// none where the ranks learn of one together at an update round.
  virtual const std::atomic<bool>* LimiterInterrupt(const std::atomic<bool>* interrupt) const = 0;
  /// The actor's finished episodes (taken from `finished`): those to record now,
  /// or none where they are handed over at the next round.
  virtual std::vector<EpisodeRecord> Finished(std::deque<EpisodeRecord>& finished) = 0;
  /// Whether `replay` may be sampled once the limiter allows an update (one
  /// process: once it holds a transition; a rank: always, its shard may be empty).
  virtual bool ReadyToUpdate(const ReplayBuffer& replay) const = 0;
  /// Before each update: whether to stop (`interrupted` here or on any rank),
  /// this shard's place in the job's replay, and the episodes to record.
  virtual UpdateRound BeforeUpdate(bool interrupted, const ReplayBuffer& replay) = 0;
  /// At a checkpoint: throws std::runtime_error when the ranks' weights differ
  /// (`weights_checksum` is computed only where there are ranks to compare).
  virtual void CheckInStep(const std::function<std::uint64_t()>& weights_checksum, std::int64_t updates) = 0;
  /// After the loop: the episodes still to record.
  virtual std::vector<EpisodeRecord> Drain() = 0;
  /// Rank 0 wrote the stage's files (the other ranks wait for them, then read them).
  virtual void FilesWritten() = 0;
};

/// `comm` of one rank: a LocalCoordinator; of several: a DataParallelCoordinator
/// taking `batch_fraction` of each batch.
std::unique_ptr<StageCoordinator> MakeCoordinator(dist::Communicator& comm, double batch_fraction);

class LocalCoordinator final : public StageCoordinator {
 public:
  bool root() const override { return true; }
  int ranks() const override { return 1; }
  const std::atomic<bool>* LimiterInterrupt(const std::atomic<bool>* interrupt) const override { return interrupt; }
  std::vector<EpisodeRecord> Finished(std::deque<EpisodeRecord>& finished) override;
  bool ReadyToUpdate(const ReplayBuffer& replay) const override { return replay.size() > 0; }
  UpdateRound BeforeUpdate(bool interrupted, const ReplayBuffer& replay) override;
  void CheckInStep(const std::function<std::uint64_t()>&, std::int64_t) override {}
  std::vector<EpisodeRecord> Drain() override { return {}; }
  void FilesWritten() override {}
};

class DataParallelCoordinator final : public StageCoordinator {
 public:
  DataParallelCoordinator(dist::Communicator& comm, double batch_fraction) : comm_(comm), fraction_(batch_fraction) {}
  bool root() const override { return comm_.root(); }
  int ranks() const override { return comm_.size(); }
  const std::atomic<bool>* LimiterInterrupt(const std::atomic<bool>*) const override { return nullptr; }
  std::vector<EpisodeRecord> Finished(std::deque<EpisodeRecord>& finished) override;
  bool ReadyToUpdate(const ReplayBuffer&) const override { return true; }
  UpdateRound BeforeUpdate(bool interrupted, const ReplayBuffer& replay) override;
  void CheckInStep(const std::function<std::uint64_t()>& weights_checksum, std::int64_t updates) override;
  std::vector<EpisodeRecord> Drain() override;
  void FilesWritten() override { comm_.Barrier(); }

 private:
  dist::Communicator& comm_;
  double fraction_;
  std::vector<EpisodeRecord> pending_;  // this rank's episodes until the next round
};

}  // namespace wingman::rl
