// Policy specs on the command line ("matrix", "straight", "team+shield", ...):
// parsed into a PolicySpec (pure, no files read), then built into a policy.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "sim/policy.h"

namespace wingman::cli {

enum class PolicyKind { kMatrix, kStraight, kCircle, kRandom, kPursuitModel, kBaitModel, kTeam, kTeamNoRoles };

struct PolicySpec {
  PolicyKind kind = PolicyKind::kMatrix;
  std::string pursuit_model;  // kPursuitModel, kTeam, kTeamNoRoles
  std::string bait_model;     // kBaitModel, kTeam
  bool shield = false;        // "+shield": the safety shield over a model-flown spec
  std::string text;           // the spec as written
};

/// Parses `spec`; throws UsageError naming `option`, the spec and the choices.
PolicySpec ParsePolicySpec(std::string_view spec, std::string_view option);

/// The policy named by `spec` (ParsePolicySpec, then the models are loaded).
std::unique_ptr<sim::Policy> MakePolicy(std::string_view spec, std::string_view option);

/// The specs MakePolicy accepts, for help texts.
const char* PolicySpecHelp();

}  // namespace wingman::cli
