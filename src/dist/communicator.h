// The collectives that data-parallel training and distributed evaluation need,
// behind one interface: a single process (Local) or the ranks of an MPI job
// (dist/mpi.h). Every collective must be called by every rank, in the same
// order. No LibTorch, no MPI header.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace wingman::dist {

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  bool root() const { return rank() == 0; }

  /// The element-wise sum over the ranks, in place on every rank.
  virtual void AllreduceSum(std::span<float> values) = 0;
  /// Every rank's `values` (the same count on each), rank 0's first.
  virtual std::vector<double> Allgather(std::span<const double> values) = 0;
  /// Every rank's bytes on rank 0, rank by rank; empty on the other ranks.
  virtual std::vector<std::string> GatherToRoot(const std::string& bytes) = 0;
  /// Rank 0's bytes, on every rank.
  virtual void Broadcast(std::string& bytes) = 0;
  virtual void Barrier() = 0;
  /// Ends every rank of the job now (after an error that the others, waiting in
  /// a collective, cannot learn of otherwise).
  [[noreturn]] virtual void Abort(int exit_code) = 0;
};

/// The communicator of one process: a job of one rank.
Communicator& Local();

/// "rank R of N: " for a message of a job of several ranks; "" for one process.
std::string RankPrefix(const Communicator& comm);

/// The share of `total` items that rank `rank` of `ranks` takes: total / ranks,
/// one more for the first total % ranks ranks.
std::int64_t ShareOf(std::int64_t total, int rank, int ranks);

/// Bytes for the gather of fixed-layout records: doubles, appended and read back
/// in order (bit-exact).
class Packer {
 public:
  void Put(double v);
  void Put(const std::string& s);
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class Unpacker {
 public:
  explicit Unpacker(const std::string& bytes) : bytes_(&bytes) {}
  double Double();
  std::string String();
  bool done() const { return at_ == bytes_->size(); }

 private:
  const std::string* bytes_;
  std::size_t at_ = 0;
};

}  // namespace wingman::dist
