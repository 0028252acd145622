#include "dist/mpi.h"

#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#ifdef WINGMAN_WITH_MPI
#include <mpi.h>
#endif

namespace wingman::dist {

bool LaunchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

#ifdef WINGMAN_WITH_MPI

bool MpiAvailable() { return true; }

namespace {

// Every call comes from the thread that joined (the learner's, the CLI's):
// MPI_THREAD_FUNNELED is all this needs.
class MpiCommunicator final : public Communicator {
 public:
  MpiCommunicator(int* argc, char*** argv) {
    int provided = 0;
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
    if (provided < MPI_THREAD_FUNNELED)
      throw std::runtime_error("the MPI library does not support MPI_THREAD_FUNNELED (expected a threaded OpenMPI)");
    // errors end the job with MPI's message rather than returning codes unread
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_ARE_FATAL);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiCommunicator() override {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void AllreduceSum(std::span<float> values) override {
    // MPI counts are ints: reduce in chunks below 2^31
    constexpr std::size_t kChunk = std::size_t{1} << 30;
    for (std::size_t at = 0; at < values.size(); at += kChunk) {
      const int n = static_cast<int>(std::min(kChunk, values.size() - at));
      MPI_Allreduce(MPI_IN_PLACE, values.data() + at, n, MPI_FLOAT, MPI_SUM, MPI_COMM_WORLD);
    }
  }

  std::vector<double> Allgather(std::span<const double> values) override {
    std::vector<double> all(values.size() * static_cast<std::size_t>(size_));
    MPI_Allgather(values.data(), static_cast<int>(values.size()), MPI_DOUBLE, all.data(),
                  static_cast<int>(values.size()), MPI_DOUBLE, MPI_COMM_WORLD);
    return all;
  }

  std::vector<std::string> GatherToRoot(const std::string& bytes) override {
    if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max() / size_))
      throw std::runtime_error("dist: a gather of " + std::to_string(bytes.size()) +
                               " bytes per rank is too large for MPI's int counts");
    const int mine = static_cast<int>(bytes.size());
    std::vector<int> counts(size_), offsets(size_);
    MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::string all;
    if (rank_ == 0) {
      std::size_t total = 0;
      for (int r = 0; r < size_; ++r) {
        offsets[r] = static_cast<int>(total);
        total += static_cast<std::size_t>(counts[r]);
      }
      all.resize(total);
    }
    MPI_Gatherv(bytes.data(), mine, MPI_CHAR, all.data(), counts.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
    std::vector<std::string> parts;
    if (rank_ == 0)
      for (int r = 0; r < size_; ++r) parts.push_back(all.substr(offsets[r], counts[r]));
    return parts;
  }

  void Broadcast(std::string& bytes) override {
    long long n = static_cast<long long>(bytes.size());
    MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    bytes.resize(static_cast<std::size_t>(n));
    MPI_Bcast(bytes.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  }

  void Barrier() override { MPI_Barrier(MPI_COMM_WORLD); }

  [[noreturn]] void Abort(int exit_code) override {
    MPI_Abort(MPI_COMM_WORLD, exit_code);
    std::exit(exit_code);  // MPI_Abort does not return; this is for the compiler
  }

 private:
  int rank_ = 0, size_ = 1;
};

}  // namespace

Communicator& JoinJob(int* argc, char*** argv) {
  if (!LaunchedByMpi()) return Local();
  static MpiCommunicator world(argc, argv);
  return world;
}

#else

bool MpiAvailable() { return false; }

Communicator& JoinJob(int*, char***) {
  if (LaunchedByMpi())
    throw std::runtime_error(
        "started by mpirun, but this wingman was built without MPI (install libopenmpi-dev "
        "with scripts/setup.sh and rebuild)");
  return Local();
}

#endif

}  // namespace wingman::dist
