#include "dist/communicator.h"

#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace wingman::dist {

namespace {

class LocalCommunicator final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void AllreduceSum(std::span<float>) override {}
  std::vector<double> Allgather(std::span<const double> values) override { return {values.begin(), values.end()}; }
  std::vector<std::string> GatherToRoot(const std::string& bytes) override { return {bytes}; }
  void Broadcast(std::string&) override {}
  void Barrier() override {}
  [[noreturn]] void Abort(int exit_code) override { std::exit(exit_code); }
};

}  // namespace

Communicator& Local() {
  static LocalCommunicator local;
  return local;
}

std::string RankPrefix(const Communicator& comm) {
  return comm.size() > 1 ? fmt::format("rank {} of {}: ", comm.rank(), comm.size()) : std::string();
}

std::int64_t ShareOf(std::int64_t total, int rank, int ranks) { return total / ranks + (rank < total % ranks ? 1 : 0); }

void Packer::Put(double v) {
  char raw[sizeof v];
  std::memcpy(raw, &v, sizeof v);
  bytes_.append(raw, sizeof v);
}

void Packer::Put(const std::string& s) {
  Put(static_cast<double>(s.size()));
  bytes_ += s;
}

double Unpacker::Double() {
  if (bytes_->size() - at_ < sizeof(double)) throw std::runtime_error("dist: a gathered record ends early");
  double v;
  std::memcpy(&v, bytes_->data() + at_, sizeof v);
  at_ += sizeof v;
  return v;
}

std::string Unpacker::String() {
  const double n = Double();
  if (!(n >= 0.0) || n > static_cast<double>(bytes_->size() - at_))
    throw std::runtime_error("dist: a gathered string is longer than its record");
  std::string s = bytes_->substr(at_, static_cast<std::size_t>(n));
  at_ += s.size();
  return s;
}

}  // namespace wingman::dist
