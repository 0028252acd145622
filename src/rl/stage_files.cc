#include "rl/stage_files.h"

#include <algorithm>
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

MetricsWriter::MetricsWriter(const fs::path& csv, bool append)
    : path_(csv), out_(csv, append ? std::ios::app : std::ios::trunc) {
  if (!out_) throw std::runtime_error(csv.string() + ": cannot write");
  if (!append) {
    out_ << kMetricsHeader << "\n";
    Flush();
  }
}

void MetricsWriter::Write(const EpisodeRecord& r, std::int64_t episode, double loss, double wall_s) {
  out_ << fmt::format("{},{},{},{:.4f},{},{:.5f},{:.6f},{:.2f}\n", r.step, episode, r.env, r.reward,
                      sim::OutcomeName(r.outcome), r.epsilon, loss, wall_s);
}

void MetricsWriter::Flush() {
  out_.flush();
  if (!out_) throw std::runtime_error(path_.string() + ": cannot write");
}

std::vector<EpisodePoint> ReadMetrics(const fs::path& csv) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error(csv.string() + ": cannot read the metrics");
  std::string line;
  if (!std::getline(in, line) || line != kMetricsHeader)
    throw std::runtime_error(fmt::format("{}: not a metrics file (expected the header {})", csv.string(), kMetricsHeader));
  std::vector<EpisodePoint> points;
  for (std::size_t row = 2; std::getline(in, line); ++row) {
    // step,episode,env,episode_reward,outcome,epsilon,loss,wall_s
    std::vector<std::string> f;
    std::size_t start = 0;
    for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1)
      f.push_back(line.substr(start, comma - start));
    f.push_back(line.substr(start));
    try {
      if (f.size() != 8) throw std::invalid_argument("fields");
      points.push_back({std::stod(f[0]), std::stod(f[3]), std::stod(f[7]), f[4] == "win", std::stod(f[5])});
    } catch (const std::exception&) {
      throw std::runtime_error(fmt::format("{}:{}: expected 8 fields ({}), got '{}'", csv.string(), row,
                                           kMetricsHeader, line));
    }
  }
  return points;
}

std::vector<std::pair<double, double>> MovingAverage(const std::vector<EpisodePoint>& points, bool by_wall, int window) {
  std::vector<std::pair<double, double>> curve;
  double sum = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    sum += points[i].reward;
    if (i >= static_cast<std::size_t>(window)) sum -= points[i - window].reward;
    const double n = static_cast<double>(std::min<std::size_t>(i + 1, window));
    curve.emplace_back(by_wall ? points[i].wall_s : points[i].step, sum / n);
  }
  return curve;
}

}  // namespace wingman::rl
