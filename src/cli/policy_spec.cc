#include "cli/policy_spec.h"

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/errors.h"
#include "sim/matrix_game.h"
#include "sim/scripted.h"
#include "team/allocation.h"
#ifdef WINGMAN_WITH_TORCH
#include "rl/network_policy.h"
#include "rl/team_policy.h"
#endif

namespace wingman::cli {

namespace {

constexpr std::string_view kShieldSuffix = "+shield";

#ifdef WINGMAN_WITH_TORCH
constexpr bool kWithTorch = true;

std::unique_ptr<sim::Policy> MakeModelPolicy(const PolicySpec& spec, std::string_view option) {
  const bool pursuit = spec.kind == PolicyKind::kPursuitModel;
  const std::string role = pursuit ? "pursuit" : "bait";
  const std::string& file = pursuit ? spec.pursuit_model : spec.bait_model;
  auto policy = std::make_unique<rl::NetworkPolicy>(file, spec.text, spec.shield);
  if (policy->info().role != role) {
    throw UsageError(std::string(option) + " " + role + ":" + file + ": the model file holds a " + policy->info().role +
                     " policy, not a " + role + " one");
  }
  return policy;
}

// A team of the shipped models (or the spec's) under allocation `kMode`; the bait model
// is read only when the mode flies the bait network (team::NeedsBaitModel).
template <team::AllocationMode kMode>
std::unique_ptr<sim::Policy> MakeTeam(const PolicySpec& s, std::string_view) {
  return std::make_unique<rl::TeamPolicy>(s.pursuit_model, s.bait_model, kMode, s.text, s.shield);
}
#else
constexpr bool kWithTorch = false;

// Model-flown specs still parse (parsing reads no file); flying one needs LibTorch.
std::unique_ptr<sim::Policy> WithoutTorch(const PolicySpec& spec, std::string_view option) {
  throw UsageError("unknown policy '" + spec.text + "' for " + std::string(option) + ": expected " + PolicySpecHelp() +
                   " (this wingman was built without LibTorch, so without model-flown policies)");
}
constexpr auto MakeModelPolicy = WithoutTorch;
template <team::AllocationMode>
constexpr auto MakeTeam = WithoutTorch;
#endif

template <typename P>
std::unique_ptr<sim::Policy> Make(const PolicySpec&, std::string_view) {
  return std::make_unique<P>();
}

void NoArgument(std::string_view, PolicySpec&) {}

void PaperTeamModels(std::string_view arg, PolicySpec& p) {
  p.pursuit_model = ShippedModelPath(kPaperPursuitModel);
  p.bait_model = ShippedModelPath(kPaperBaitModel);
  if (arg.empty()) return;
  const auto comma = arg.find(',');
  if (comma == std::string_view::npos || comma == 0 || comma + 1 == arg.size())
    throw std::invalid_argument("expected team-paper:PURSUIT_MODEL,BAIT_MODEL");
  p.pursuit_model = std::string(arg.substr(0, comma));
  p.bait_model = std::string(arg.substr(comma + 1));
}

void TeamModel(std::string_view arg, PolicySpec& p) {
  if (arg.find(',') != std::string_view::npos)
    throw std::invalid_argument(
        "expected one model, every red a pursuer (the paper's roles with a bait: team-paper:PURSUIT,BAIT)");
  p.pursuit_model = arg.empty() ? ShippedModelPath(kShippedTeamModel) : std::string(arg);
}
void PursuitModel(std::string_view arg, PolicySpec& p) { p.pursuit_model = std::string(arg); }
void BaitModel(std::string_view arg, PolicySpec& p) { p.bait_model = std::string(arg); }

const PolicyEntry kRegistry[] = {
    {"matrix", PolicyKind::kMatrix, "matrix", "", PolicyArgument::kNone, false, NoArgument,
     Make<sim::MatrixGamePolicy>},
    {"straight", PolicyKind::kStraight, "straight", "", PolicyArgument::kNone, false, NoArgument,
     Make<sim::StraightPolicy>},
    {"circle", PolicyKind::kCircle, "circle", "", PolicyArgument::kNone, false, NoArgument, Make<sim::CirclePolicy>},
    {"random", PolicyKind::kRandom, "random", "", PolicyArgument::kNone, false, NoArgument, Make<sim::RandomPolicy>},
    {"pursuit", PolicyKind::kPursuitModel, "pursuit:PATH", "", PolicyArgument::kRequired, true, PursuitModel,
     MakeModelPolicy},
    {"bait", PolicyKind::kBaitModel, "bait:PATH", "a trained model file", PolicyArgument::kRequired, true, BaitModel,
     MakeModelPolicy},
    {"team", PolicyKind::kTeam, "team[:PURSUIT]",
     "the shipped team: every red pursues its nearest live blue; default models/team.pt", PolicyArgument::kOptional,
     true, TeamModel, MakeTeam<team::AllocationMode::kNearestPursuit>},
    {"team-paper", PolicyKind::kTeamPaper, "team-paper[:PURSUIT,BAIT]",
     "the paper's Table I roles and targets; default models/team-pursuit.pt,models/team-bait.pt",
     PolicyArgument::kOptional, true, PaperTeamModels, MakeTeam<team::AllocationMode::kTableI>},
    {"team-extend", PolicyKind::kTeamExtend, "team-extend[:PURSUIT]",
     "team's, the red off a blue's nose in a slow fight of two on that blue leaving it for a while; model as team's",
     PolicyArgument::kOptional, true, TeamModel, MakeTeam<team::AllocationMode::kExtend>},
};

// Names that no longer fly, with what to write instead (an old script fails with
// one line that says where its policy went).
struct RetiredName {
  std::string_view name, instead;
};
constexpr RetiredName kRetired[] = {
    {"team-no-roles", "renamed: team[:PURSUIT] flies every red on its nearest live blue"},
    {"team-lure", "removed: measured worse than team (docs/experiments/, last in commit c12fb9f)"},
    {"team-focus", "removed: measured worse than team (docs/experiments/, last in commit c12fb9f)"},
    {"team-cover", "removed: measured worse than team (docs/experiments/, last in commit c12fb9f)"},
    {"team-drag", "removed: measured worse than team (docs/experiments/, last in commit c12fb9f)"},
    {"team-escort", "removed: measured worse than team (docs/experiments/, last in commit c12fb9f)"},
    {"team-bracket", "removed: measured worse than team (docs/experiments/, last in commit c12fb9f)"},
};

// What this build can fly: the help lists only these.
bool Available(const PolicyEntry& entry) { return !entry.model_flown || kWithTorch; }

}  // namespace

std::span<const PolicyEntry> PolicyRegistry() { return kRegistry; }

std::string ShippedModelPath(std::string_view file) {
  const char* dir = std::getenv("WINGMAN_MODELS");
  return ((dir != nullptr && *dir != '\0') ? std::filesystem::path(dir) : std::filesystem::path("models")) / file;
}

const char* PolicySpecHelp() {
  static const std::string help = [] {
    std::string h;
    bool any_model = false;
    std::vector<PolicyEntry> entries;
    for (const PolicyEntry& e : PolicyRegistry())
      if (Available(e)) entries.push_back(e);
    for (std::size_t k = 0; k < entries.size(); ++k) {
      if (k > 0) h += k + 1 == entries.size() ? " or " : ", ";
      h += entries[k].usage;
      if (!entries[k].help.empty()) h += " (" + std::string(entries[k].help) + ")";
      any_model = any_model || entries[k].model_flown;
    }
    if (any_model) h += "; a model-flown spec may end in +shield (the safety shield)";
    return h;
  }();
  return help.c_str();
}

PolicySpec ParsePolicySpec(std::string_view spec, std::string_view option) {
  PolicySpec p;
  p.text = std::string(spec);
  auto unknown = [&](const std::string& why) {
    return UsageError("unknown policy '" + p.text + "' for " + std::string(option) + ": " + why);
  };
  if (spec.size() > kShieldSuffix.size() && spec.substr(spec.size() - kShieldSuffix.size()) == kShieldSuffix) {
    p.shield = true;
    spec.remove_suffix(kShieldSuffix.size());
  }
  const std::size_t colon = spec.find(':');
  const std::string_view name = spec.substr(0, colon);
  const bool has_argument = colon != std::string_view::npos;
  const std::string_view argument = has_argument ? spec.substr(colon + 1) : std::string_view();
  for (const PolicyEntry& entry : PolicyRegistry()) {
    if (entry.name != name) continue;
    const bool bad_argument = (entry.argument == PolicyArgument::kNone && has_argument) ||
                              (entry.argument != PolicyArgument::kNone && has_argument && argument.empty()) ||
                              (entry.argument == PolicyArgument::kRequired && !has_argument);
    if (bad_argument) {
      if (entry.argument == PolicyArgument::kOptional)
        throw UsageError(std::string(option) + " " + std::string(spec) + ": expected " + std::string(entry.usage));
      break;
    }
    if (p.shield && !entry.model_flown) break;
    p.kind = entry.kind;
    try {
      entry.parse_argument(argument, p);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string(option) + " " + std::string(spec) + ": " + e.what());
    }
    return p;
  }
  for (const RetiredName& retired : kRetired)
    if (retired.name == name) throw unknown(std::string(retired.instead));
  if (p.shield) {
    std::string flown;
    for (const PolicyEntry& entry : PolicyRegistry())
      if (entry.model_flown) flown += (flown.empty() ? "" : ", ") + std::string(entry.usage);
    throw unknown("+shield needs a model-flown spec (" + flown + ")");
  }
  throw unknown(std::string("expected ") + PolicySpecHelp());
}

std::unique_ptr<sim::Policy> MakePolicy(std::string_view spec_text, std::string_view option) {
  const PolicySpec spec = ParsePolicySpec(spec_text, option);
  for (const PolicyEntry& entry : PolicyRegistry())
    if (entry.kind == spec.kind) return entry.make(spec, option);
  throw UsageError("unknown policy '" + spec.text + "' for " + std::string(option));  // unreachable: parsed above
}

}  // namespace wingman::cli
