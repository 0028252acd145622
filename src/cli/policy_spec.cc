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

std::unique_ptr<sim::Policy> MakePolicy(std::string_view spec, std::string_view option) {
  if (spec == "matrix") return std::make_unique<sim::MatrixGamePolicy>();
  if (spec == "straight") return std::make_unique<sim::StraightPolicy>();
  if (spec == "circle") return std::make_unique<sim::CirclePolicy>();
  if (spec == "random") return std::make_unique<sim::RandomPolicy>();
#ifdef WINGMAN_WITH_TORCH
  constexpr std::string_view kShield = "+shield";
  const bool shield = spec.size() > kShield.size() && spec.substr(spec.size() - kShield.size()) == kShield;
  const std::string full(spec);
  if (shield) spec.remove_suffix(kShield.size());
  const std::string text(spec);
  if (text == "team" || text.rfind("team:", 0) == 0) {
    std::string pursuit = "models/team-pursuit.pt", bait = "models/team-bait.pt";
    if (text != "team") {
      const std::string paths = text.substr(5);
      const auto comma = paths.find(',');
      if (comma == std::string::npos || comma == 0 || comma + 1 == paths.size())
        throw UsageError(std::string(option) + " " + text + ": expected team:PURSUIT_MODEL,BAIT_MODEL");
      pursuit = paths.substr(0, comma);
      bait = paths.substr(comma + 1);
    }
    return std::make_unique<rl::TeamPolicy>(pursuit, bait, true, full, shield);
  }
  if (text == "team-no-roles" || text.rfind("team-no-roles:", 0) == 0) {
    const std::string pursuit = text == "team-no-roles" ? "models/team-pursuit.pt" : text.substr(14);
    return std::make_unique<rl::TeamPolicy>(pursuit, "", false, full, shield);
  }
  for (std::string_view role : {"pursuit", "bait"}) {
    if (spec.size() > role.size() + 1 && spec.substr(0, role.size()) == role && spec[role.size()] == ':') {
      auto policy = std::make_unique<rl::NetworkPolicy>(std::string(spec.substr(role.size() + 1)), full, shield);
      if (policy->info().role != role) {
        throw UsageError(std::string(option) + " " + std::string(spec) + ": the model file holds a " +
                         policy->info().role + " policy, not a " + std::string(role) + " one");
      }
      return policy;
    }
  }
  if (shield)
    throw UsageError("unknown policy '" + full + "' for " + std::string(option) +
                     ": +shield needs a model-flown spec (pursuit:PATH, bait:PATH, team, team-no-roles)");
#endif
  throw UsageError("unknown policy '" + std::string(spec) + "' for " + std::string(option) +
                   ": expected " + PolicySpecHelp());
}

}  // namespace wingman::cli
