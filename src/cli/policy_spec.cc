#include "cli/policy_spec.h"

#include <string>

#include "cli/errors.h"
#include "sim/matrix_game.h"
#include "sim/scripted.h"
#ifdef WINGMAN_WITH_TORCH
#include "rl/network_policy.h"
#include "rl/team_policy.h"
#endif

namespace wingman::cli {

const char* PolicySpecHelp() {
#ifdef WINGMAN_WITH_TORCH
  return "matrix, straight, circle, random, pursuit:PATH, bait:PATH (a trained model file), "
         "team[:PURSUIT,BAIT] (allocator + models, default models/team-pursuit.pt,models/team-bait.pt) or "
         "team-no-roles[:PURSUIT] (default models/team-pursuit.pt); a model-flown spec may end in +shield "
         "(the safety shield)";
#else
  return "matrix, straight, circle or random";
#endif
}

namespace {

bool StartsWith(std::string_view text, std::string_view prefix) { return text.substr(0, prefix.size()) == prefix; }

}  // namespace

PolicySpec ParsePolicySpec(std::string_view spec, std::string_view option) {
  PolicySpec p;
  p.text = std::string(spec);
  auto unknown = [&](const std::string& why) {
    return UsageError("unknown policy '" + p.text + "' for " + std::string(option) + ": " + why);
  };
  if (spec == "matrix") return p;
  if (spec == "straight" || spec == "circle" || spec == "random") {
    p.kind = spec == "straight" ? PolicyKind::kStraight : spec == "circle" ? PolicyKind::kCircle : PolicyKind::kRandom;
    return p;
  }
  constexpr std::string_view kShield = "+shield";
  if (spec.size() > kShield.size() && spec.substr(spec.size() - kShield.size()) == kShield) {
    p.shield = true;
    spec.remove_suffix(kShield.size());
  }
  const std::string text(spec);
  if (text == "team" || StartsWith(text, "team:")) {
    p.kind = PolicyKind::kTeam;
    p.pursuit_model = "models/team-pursuit.pt";
    p.bait_model = "models/team-bait.pt";
    if (text != "team") {
      const std::string paths = text.substr(5);
      const auto comma = paths.find(',');
      if (comma == std::string::npos || comma == 0 || comma + 1 == paths.size())
        throw UsageError(std::string(option) + " " + text + ": expected team:PURSUIT_MODEL,BAIT_MODEL");
      p.pursuit_model = paths.substr(0, comma);
      p.bait_model = paths.substr(comma + 1);
    }
    return p;
  }
  if (text == "team-no-roles" || StartsWith(text, "team-no-roles:")) {
    p.kind = PolicyKind::kTeamNoRoles;
    p.pursuit_model = text == "team-no-roles" ? "models/team-pursuit.pt" : text.substr(14);
    if (p.pursuit_model.empty()) throw UsageError(std::string(option) + " " + text + ": expected team-no-roles:PURSUIT_MODEL");
    return p;
  }
  for (const auto& [role, kind] : {std::pair{std::string_view("pursuit"), PolicyKind::kPursuitModel},
                                   std::pair{std::string_view("bait"), PolicyKind::kBaitModel}}) {
    if (spec.size() > role.size() + 1 && StartsWith(spec, role) && spec[role.size()] == ':') {
      p.kind = kind;
      (kind == PolicyKind::kPursuitModel ? p.pursuit_model : p.bait_model) = std::string(spec.substr(role.size() + 1));
      return p;
    }
  }
  if (p.shield) throw unknown("+shield needs a model-flown spec (pursuit:PATH, bait:PATH, team, team-no-roles)");
  throw unknown(std::string("expected ") + PolicySpecHelp());
}

std::unique_ptr<sim::Policy> MakePolicy(std::string_view spec_text, std::string_view option) {
  const PolicySpec spec = ParsePolicySpec(spec_text, option);
  switch (spec.kind) {
    case PolicyKind::kMatrix: return std::make_unique<sim::MatrixGamePolicy>();
    case PolicyKind::kStraight: return std::make_unique<sim::StraightPolicy>();
    case PolicyKind::kCircle: return std::make_unique<sim::CirclePolicy>();
    case PolicyKind::kRandom: return std::make_unique<sim::RandomPolicy>();
    default: break;
  }
#ifdef WINGMAN_WITH_TORCH
  if (spec.kind == PolicyKind::kTeam)
    return std::make_unique<rl::TeamPolicy>(spec.pursuit_model, spec.bait_model, true, spec.text, spec.shield);
  if (spec.kind == PolicyKind::kTeamNoRoles)
    return std::make_unique<rl::TeamPolicy>(spec.pursuit_model, "", false, spec.text, spec.shield);
  const bool pursuit = spec.kind == PolicyKind::kPursuitModel;
  const std::string role = pursuit ? "pursuit" : "bait";
  const std::string& file = pursuit ? spec.pursuit_model : spec.bait_model;
  auto policy = std::make_unique<rl::NetworkPolicy>(file, spec.text, spec.shield);
  if (policy->info().role != role) {
    throw UsageError(std::string(option) + " " + role + ":" + file + ": the model file holds a " + policy->info().role +
                     " policy, not a " + role + " one");
  }
  return policy;
#else
  throw UsageError("unknown policy '" + spec.text + "' for " + std::string(option) + ": expected " + PolicySpecHelp() +
                   " (this wingman was built without LibTorch, so without model-flown policies)");
#endif
}

}  // namespace wingman::cli
