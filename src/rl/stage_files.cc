#include "rl/stage_files.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "rl/model_file.h"

namespace wingman::rl {

namespace fs = std::filesystem;

namespace {

// Fault injection for the kill-and-resume test (tests/scripts/kill_resume.sh):
// WINGMAN_FAULT_CHECKPOINT_DELAY_MS widens each step of a checkpoint write so
// that random kills land inside it. Unset in normal runs.
void FaultDelay() {
  static const int ms = [] {
    const char* v = std::getenv("WINGMAN_FAULT_CHECKPOINT_DELAY_MS");
    return v == nullptr ? 0 : std::max(0, std::atoi(v));
  }();
  if (ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(ms));
}

// Fault injection for the checkpoint-failure test (tests/scripts/run_folders.sh):
// WINGMAN_FAULT_CHECKPOINT_WRITE=N fails the N-th checkpoint write of the process
// as a full disk would, once its files are written but before it is swapped in.
void FaultWrite(const fs::path& file) {
  static const long n = [] {
    const char* v = std::getenv("WINGMAN_FAULT_CHECKPOINT_WRITE");
    return v == nullptr ? 0L : std::max(0L, std::atol(v));
  }();
  static std::atomic<long> writes{0};
  if (n > 0 && ++writes == n)
    throw std::runtime_error(fmt::format("cannot write {}: {} (WINGMAN_FAULT_CHECKPOINT_WRITE={})", file.string(),
                                         std::system_category().message(ENOSPC), n));
}

}  // namespace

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
      throw std::runtime_error(csv.string() + ": not a Wingman metrics file (expected the header " +
                               std::string(kMetricsHeader) + ")");
  }
  std::int64_t rows = 0;
  while (rows < episodes && std::getline(in, line)) {
    if (in.eof()) break;  // the last line had no newline: cut short by a kill
    kept += line + "\n";
    ++rows;
  }
  if (rows < episodes) {
    throw std::runtime_error(
        fmt::format("{}: {} whole rows but the checkpoint counts {} episodes (the metrics and the "
                    "checkpoint disagree)",
                    csv.string(), rows, episodes));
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

namespace {

// Every row of `csv` after its header (which must be `header`) split at commas,
// to `row(fields)`; a row it throws on becomes one error naming the file, the
// line, what a row holds (`expected`) and the row itself.
void ForEachCsvRow(const fs::path& csv, std::string_view header, const char* what, const std::string& expected,
                   const std::function<void(const std::vector<std::string>&)>& row) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read the {}", csv.string(), what));
  std::string line;
  if (!std::getline(in, line) || line != header)
    throw std::runtime_error(fmt::format("{}: not a {} file (expected the header {})", csv.string(), what, header));
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    std::vector<std::string> f;
    std::size_t start = 0;
    for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1)
      f.push_back(line.substr(start, comma - start));
    f.push_back(line.substr(start));
    try {
      row(f);
    } catch (const std::exception&) {
      throw std::runtime_error(fmt::format("{}:{}: expected {}, got '{}'", csv.string(), number, expected, line));
    }
  }
}

}  // namespace

std::vector<EpisodePoint> ReadMetrics(const fs::path& csv) {
  std::vector<EpisodePoint> points;
  // step,episode,env,episode_reward,outcome,epsilon,loss,wall_s
  ForEachCsvRow(csv, kMetricsHeader, "metrics", fmt::format("8 fields ({})", kMetricsHeader),
                [&](const std::vector<std::string>& f) {
                  if (f.size() != 8) throw std::invalid_argument("fields");
                  points.push_back({std::stod(f[0]), std::stod(f[3]), std::stod(f[7]), f[4] == "win", std::stod(f[5])});
                });
  return points;
}

namespace {

constexpr const char* kSnapshotsHeader = "env_steps,updates,wall_s,file";

}  // namespace

std::vector<SnapshotRow> ReadSnapshots(const fs::path& csv) {
  std::vector<SnapshotRow> rows;
  ForEachCsvRow(csv, kSnapshotsHeader, "snapshots", fmt::format("{} (counts, seconds, a file)", kSnapshotsHeader),
                [&](const std::vector<std::string>& f) {
                  if (f.size() != 4 || f[3].empty()) throw std::invalid_argument("fields");
                  std::size_t used = 0;
                  SnapshotRow r;
                  r.env_steps = std::stoll(f[0], &used);
                  if (used != f[0].size() || r.env_steps < 0) throw std::invalid_argument("steps");
                  r.updates = std::stoll(f[1], &used);
                  if (used != f[1].size() || r.updates < 0) throw std::invalid_argument("updates");
                  r.wall_s = std::stod(f[2], &used);
                  if (used != f[2].size() || !std::isfinite(r.wall_s) || r.wall_s < 0)
                    throw std::invalid_argument("wall");
                  r.file = csv.parent_path() / f[3];
                  rows.push_back(r);
                });
  return rows;
}

SnapshotLog::SnapshotLog(fs::path out, std::int64_t every_steps, std::int64_t start_steps, bool resumed)
    : out_(std::move(out)), every_(every_steps), next_(every_steps) {
  if (every_ <= 0) return;
  const fs::path csv = out_ / "snapshots.csv";
  if (resumed && fs::exists(csv)) {
    for (const SnapshotRow& r : ReadSnapshots(csv))
      if (r.env_steps <= start_steps) rows_.push_back(r);
  }
  // due from the last one kept: a period missed by a kill between a checkpoint and
  // its snapshot is taken at once on resuming
  if (!rows_.empty()) {
    last_ = rows_.back().env_steps;
    next_ = (last_ / every_ + 1) * every_;
  }
  WriteCsv();
}

void SnapshotLog::Take(std::int64_t env_steps, std::int64_t updates, double wall_s,
                       const std::function<void(const fs::path&)>& save) {
  const fs::path relative = fs::path("snapshots") / fmt::format("model-{}.pt", env_steps);
  io::EnsureDirectory(out_ / "snapshots");
  save(out_ / relative);
  rows_.push_back({env_steps, updates, wall_s, out_ / relative});
  WriteCsv();
  last_ = env_steps;
  next_ = (env_steps / every_ + 1) * every_;
}

void SnapshotLog::WriteCsv() const {
  std::string text = std::string(kSnapshotsHeader) + "\n";
  for (const SnapshotRow& r : rows_)
    text +=
        fmt::format("{},{},{:.3f},{}\n", r.env_steps, r.updates, r.wall_s, r.file.lexically_relative(out_).string());
  io::WriteFileAtomically(out_ / "snapshots.csv", text);
}

std::vector<std::pair<double, double>> MovingAverage(const std::vector<EpisodePoint>& points, bool by_wall,
                                                     int window) {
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

void WriteCheckpoint(const fs::path& out, const std::function<void(const fs::path&)>& save_weights,
                     const std::string& state_json, const std::string& settings_toml) {
  // a complete new directory is built beside the old one, then swapped in; a
  // kill between the renames leaves checkpoint.old whole (RecoverCheckpoint)
  const fs::path tmp = out / "checkpoint.tmp";
  const fs::path dir = out / "checkpoint";
  const fs::path old = out / "checkpoint.old";
  fs::remove_all(tmp);
  try {
    save_weights(tmp);
    FaultDelay();
    io::WriteFileAtomically(tmp / "state.json", state_json);
    io::WriteFileAtomically(tmp / "config.toml", settings_toml);
    FaultWrite(tmp / "config.toml");
  } catch (const std::exception& e) {
    // a write that failed (disk full, quota, I/O) leaves the last checkpoint as it was
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
    throw std::runtime_error(
        fmt::format("checkpoint not saved (the previous one in {} is kept): {}", dir.string(), e.what()));
  }
  RecoverCheckpoint(out);  // a swap a kill left half done is finished first
  fs::remove_all(old);
  if (fs::exists(dir)) fs::rename(dir, old);
  FaultDelay();
  fs::rename(tmp, dir);
  FaultDelay();
  fs::remove_all(old);
}

namespace {

// Whether the settings TOML at `file`, read by this build, digests to `digest`.
bool SameSettingsReread(const fs::path& file, const std::string& digest,
                        const std::function<std::string(const std::string&)>& reread_digest) {
  if (!reread_digest || !fs::exists(file)) return false;
  try {
    return reread_digest(io::ReadFile(file)) == digest;
  } catch (const std::exception&) {
    return false;  // a key this build does not know, or a value it refuses: other settings
  }
}

}  // namespace

ResumePoint Resume(const fs::path& out, const std::string& stage_name, std::int64_t stage_env_steps,
                   const std::string& digest, const std::string& expected_hidden,
                   const std::function<void(const fs::path&, std::int64_t)>& load,
                   const std::function<std::string(const std::string&)>& reread_digest) {
  const fs::path checkpoint = RecoverCheckpoint(out);
  const fs::path state_file = checkpoint / "state.json", metrics = out / "metrics.csv";
  if (!fs::exists(state_file)) {
    if (fs::exists(metrics)) {
      throw ModelError(
          fmt::format("{}: the stage has metrics but no checkpoint to resume from (expected {}; "
                      "start over without --resume)",
                      out.string(), state_file.string()));
    }
    spdlog::info("{}: nothing to resume in {}: starting the stage", stage_name, out.string());
    return {};
  }
  ResumePoint p;
  std::string written_stage, hidden, written_digest;
  std::int64_t updates = 0;
  try {
    std::ifstream in(state_file);
    const nlohmann::json state = nlohmann::json::parse(in);
    written_stage = state.at("stage").get<std::string>();
    hidden = state.at("hidden").get<std::string>();
    written_digest = state.value("settings_digest", std::string());
    updates = state.at("updates").get<std::int64_t>();
    p.env_steps = state.at("env_steps").get<std::int64_t>();
    p.episodes = state.at("episodes").get<std::int64_t>();
    p.wall_s = state.at("wall_s").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw ModelError(fmt::format("{}: not a Wingman checkpoint state ({})", state_file.string(), e.what()));
  }
  if (written_stage != stage_name)
    throw ModelError(
        fmt::format("{}: the checkpoint is of stage '{}', not '{}'", checkpoint.string(), written_stage, stage_name));
  if (hidden != expected_hidden)
    throw ModelError(fmt::format("{}: the checkpoint has hidden layers {} but the config expects {} (learner.hidden)",
                                 checkpoint.string(), hidden, expected_hidden));
  if (written_digest.empty()) {
    spdlog::warn("{}: the checkpoint predates settings digests: its settings cannot be checked", checkpoint.string());
  } else if (written_digest != digest && SameSettingsReread(checkpoint / "config.toml", digest, reread_digest)) {
    spdlog::info("{}: written by another build; its settings read the same here", checkpoint.string());
  } else if (written_digest != digest) {
    throw ModelError(
        fmt::format("{}: the checkpoint was written under other settings (digest {}, now {}): resume with "
                    "the same --config, --set, --pursuit and --bait, or start over without --resume",
                    checkpoint.string(), written_digest, digest));
  }
  if (p.env_steps < 0 || p.episodes < 0 || updates < 0 || !std::isfinite(p.wall_s) || p.env_steps > stage_env_steps)
    throw ModelError(
        fmt::format("{}: the checkpoint's counters are out of range for stage {}", state_file.string(), stage_name));
  load(checkpoint, updates);
  if (fs::exists(metrics))
    TruncateMetrics(metrics, p.episodes);
  else if (p.episodes > 0)
    throw ModelError(fmt::format("{}: missing, but the checkpoint counts {} episodes", metrics.string(), p.episodes));
  p.resumed = true;
  spdlog::info("{}: resuming at {} env steps, {} updates", stage_name, p.env_steps, updates);
  return p;
}

}  // namespace wingman::rl
