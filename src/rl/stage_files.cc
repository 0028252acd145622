#include "rl/stage_files.h"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

namespace wingman::rl {

namespace fs = std::filesystem;

std::uint64_t Fnv1a64(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string Digest(std::string_view text) { return fmt::format("{:016x}", Fnv1a64(text)); }

fs::path RecoverCheckpoint(const fs::path& out) {
  const fs::path dir = out / "checkpoint", old = out / "checkpoint.old";
  // the swap renames checkpoint -> checkpoint.old, then checkpoint.tmp -> checkpoint;
  // checkpoint.old is whole until the new one is in place
  if (!fs::exists(dir) && fs::exists(old / "state.json")) fs::rename(old, dir);
  return dir;
}

void TruncateMetrics(const fs::path& csv, std::int64_t episodes) {
  std::ifstream in(csv, std::ios::binary);
  if (!in) throw std::runtime_error(csv.string() + ": cannot read the metrics");
  std::string line, kept = std::string(kMetricsHeader) + "\n";
  if (!std::getline(in, line) || line != kMetricsHeader) {
    // a kill right after the stage began can leave the header unwritten or cut
    const bool header_cut = in.eof() && kMetricsHeader.substr(0, line.size()) == line;
    if (!(header_cut && episodes == 0))
      throw std::runtime_error(csv.string() + ": not a Wingman metrics file (expected the header " + std::string(kMetricsHeader) + ")");
  }
  std::int64_t rows = 0;
  while (rows < episodes && std::getline(in, line)) {
    if (in.eof()) break;  // the last line had no newline: cut short by a kill
    kept += line + "\n";
    ++rows;
  }
  if (rows < episodes) {
    throw std::runtime_error(fmt::format("{}: {} whole rows but the checkpoint counts {} episodes (the metrics and the "
                                         "checkpoint disagree)", csv.string(), rows, episodes));
  }
  const fs::path tmp = csv.string() + ".tmp";
  {
    std::ofstream outf(tmp, std::ios::binary | std::ios::trunc);
    outf << kept;
    outf.flush();
    if (!outf) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  fs::rename(tmp, csv);
}

}  // namespace wingman::rl
