#include "rl/provenance.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <vector>

#include "rl/model_file.h"
#include "rl/stage_files.h"
#include "rl/weights_file.h"
#include "sim/actions.h"

#include "wingman_commit.h"  // generated at build time (cmake/commit.cmake)

namespace wingman::rl {

const char* BuildCommit() { return WINGMAN_GIT_COMMIT; }

namespace {

Weights LoadAny(const std::filesystem::path& file) {
  return LoadWeights(file, kAnyObservationPreset, sim::kActionCount);
}

nlohmann::ordered_json Parent(const std::filesystem::path& file) {
  if (file.empty()) return nullptr;
  const std::string bytes = ReadModelFile(file);
  nlohmann::ordered_json parent = {{"file", file.string()}, {"digest", Digest(bytes)}};
  const Weights w = LoadAny(file);
  parent["provenance"] =
      w.provenance.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json::parse(w.provenance);
  return parent;
}

}  // namespace

std::string WeightsDigest(const Weights& weights) {
  std::string bytes;
  for (const std::vector<float>& t : weights.tensors)
    bytes.append(reinterpret_cast<const char*>(t.data()), t.size() * sizeof(float));
  return Digest(bytes);
}

std::string ProvenanceJson(const StageProvenance& p) {
  nlohmann::ordered_json j = {
      {"format", 1},
      {"commit", BuildCommit()},
      {"stage", p.stage},
      {"seed", p.seed},
      {"env_steps", p.env_steps},
      {"updates", p.updates},
      {"episodes", p.episodes},
      {"wall_s", p.wall_s},
      {"ranks", p.ranks},
      {"platform", p.platform.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(p.platform)},
      {"settings_digest", p.settings_digest},
      {"settings_toml", p.settings_toml},
      {"init_model", Parent(p.init_model)},
      {"partner_model", Parent(p.partner_model)}};
  return j.dump();
}

nlohmann::json ReadProvenance(const std::filesystem::path& model_file) {
  const Weights w = LoadAny(model_file);
  if (w.provenance.empty()) return nullptr;
  try {
    return nlohmann::json::parse(w.provenance);
  } catch (const nlohmann::json::exception&) {
    throw ModelError(model_file.string() + ": the provenance is not valid JSON");
  }
}

namespace {

void DescribeChain(const nlohmann::json& p, const std::string& name, std::vector<std::string>& lines) {
  if (p.is_null()) {
    lines.push_back(fmt::format("{}: no provenance (trained before models recorded it)", name));
    return;
  }
  const nlohmann::json& parent = p.value("init_model", nlohmann::json());
  if (!parent.is_null()) DescribeChain(parent.value("provenance", nlohmann::json()), parent.value("file", "?"), lines);
  std::string from = "random weights";
  if (!parent.is_null()) from = fmt::format("{} (digest {})", parent.value("file", "?"), parent.value("digest", "?"));
  std::string line = fmt::format(
      "{}: stage {}, commit {}, seed {}, settings digest {}, {} env steps, {} updates, {} episodes, {:.0f} s on {} "
      "rank(s); from {}",
      name, p.value("stage", "?"), p.value("commit", "?"), p.value("seed", 0), p.value("settings_digest", "?"),
      p.value("env_steps", 0), p.value("updates", 0), p.value("episodes", 0), p.value("wall_s", 0.0),
      p.value("ranks", 1), from);
  if (p.contains("platform") && p["platform"].is_string())
    line += fmt::format("; on {}", p["platform"].get<std::string>());
  const nlohmann::json& partner = p.value("partner_model", nlohmann::json());
  if (!partner.is_null())
    line += fmt::format("; partner {} (digest {})", partner.value("file", "?"), partner.value("digest", "?"));
  lines.push_back(line);
}

}  // namespace

std::string DescribeModel(const std::filesystem::path& model_file) {
  const Weights w = LoadAny(model_file);
  const std::string hidden = fmt::format("{}", fmt::join(w.info.hidden, ","));
  std::string out = fmt::format("{}: a {} policy, {} inputs, hidden {}, {} actions, digest {}, weights digest {}\n",
                                model_file.string(), w.info.role, w.info.inputs, hidden, w.info.actions,
                                Digest(ReadModelFile(model_file)), WeightsDigest(w));
  std::vector<std::string> lines;
  DescribeChain(ReadProvenance(model_file), model_file.string(), lines);
  for (std::size_t k = 0; k < lines.size(); ++k) out += fmt::format("  {}. {}\n", k + 1, lines[k]);
  return out;
}

}  // namespace wingman::rl
