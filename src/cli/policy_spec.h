// Policy specs on the command line ("matrix", "straight", "team+shield", ...):
// parsed into a PolicySpec (pure, no files read), then built into a policy.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "sim/policy.h"

namespace wingman::cli {

// kTeam: the shipped team (every red on its nearest live blue); kTeamPaper: the paper's
// Table I roles; kTeamExtend: the free fighter (docs/MODEL.md §16).
enum class PolicyKind {
  kMatrix,
  kStraight,
  kCircle,
  kRandom,
  kPursuitModel,
  kBaitModel,
  kTeam,
  kTeamPaper,
  kTeamExtend
};

/// The model a bare `team` (and `team-extend`) flies: the shipped team's pursuer.
inline constexpr const char* kShippedTeamModel = "team.pt";
/// The models a bare `team-paper` flies: the paper's pursuer and bait, trained in its roles.
inline constexpr const char* kPaperPursuitModel = "team-pursuit.pt";
inline constexpr const char* kPaperBaitModel = "team-bait.pt";

/// Where a bare spec's shipped model `file` is read from: under $WINGMAN_MODELS when it
/// is set (the Python package sets it to the models it carries), else under models/ of
/// the working directory (a checkout's root).
std::string ShippedModelPath(std::string_view file);

struct PolicySpec {
  PolicyKind kind = PolicyKind::kMatrix;
  std::string pursuit_model;  // kPursuitModel and every team kind
  std::string bait_model;     // kBaitModel, kTeamPaper
  bool shield = false;        // "+shield": the safety shield over a model-flown spec
  std::string text;           // the spec as written
};

/// Whether a registry entry takes an argument after a colon ("pursuit:PATH").
enum class PolicyArgument { kNone, kOptional, kRequired };

/// One kind of policy the command line names: what it is called, how it is written
/// and explained, and how it is built. The registry is the one list of them.
struct PolicyEntry {
  std::string_view name;  // before the colon: "matrix", "pursuit", "team", ...
  PolicyKind kind;
  std::string_view usage;  // "pursuit:PATH", "team-paper[:PURSUIT,BAIT]"
  std::string_view help;   // a short explanation for --help (may be empty)
  PolicyArgument argument;
  bool model_flown;  // flies trained models: may end in +shield, needs LibTorch
  void (*parse_argument)(std::string_view argument, PolicySpec& spec);  // throws std::invalid_argument
  std::unique_ptr<sim::Policy> (*make)(const PolicySpec& spec, std::string_view option);
};

/// Every policy the command line names (built without LibTorch, the model-flown ones
/// still parse but MakePolicy refuses them, and the help leaves them out).
std::span<const PolicyEntry> PolicyRegistry();

/// Parses `spec`; throws UsageError naming `option`, the spec and the choices.
PolicySpec ParsePolicySpec(std::string_view spec, std::string_view option);

/// The policy named by `spec` (ParsePolicySpec, then the models are loaded).
std::unique_ptr<sim::Policy> MakePolicy(std::string_view spec, std::string_view option);

/// The specs MakePolicy accepts, for help texts (from the registry).
const char* PolicySpecHelp();

}  // namespace wingman::cli
