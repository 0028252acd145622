#include "config/learner.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <sstream>
#include <stdexcept>

namespace wingman::config {

const char* AlgorithmName(Algorithm a) {
  switch (a) {
    case Algorithm::kDqn:
      return "dqn";
    case Algorithm::kDoubleDqn:
      return "double_dqn";
    case Algorithm::kDoubleDqnPer:
      return "double_dqn_per";
    case Algorithm::kMeaddqnPer:
      return "meaddqn_per";
  }
  return "unknown";
}

Algorithm ParseAlgorithm(const std::string& name) {
  for (Algorithm a : {Algorithm::kDqn, Algorithm::kDoubleDqn, Algorithm::kDoubleDqnPer, Algorithm::kMeaddqnPer})
    if (name == AlgorithmName(a)) return a;
  throw std::invalid_argument("unknown algorithm '" + name +
                              "': expected dqn, double_dqn, double_dqn_per or meaddqn_per");
}

const char* MultiRolesName(MultiRoles roles) {
  switch (roles) {
    case MultiRoles::kFixed:
      return "fixed";
    case MultiRoles::kReallocated:
      return "reallocated";
    case MultiRoles::kNone:
      return "none";
  }
  return "unknown";
}

MultiRoles ParseMultiRoles(const std::string& name) {
  for (MultiRoles r : {MultiRoles::kFixed, MultiRoles::kReallocated, MultiRoles::kNone})
    if (name == MultiRolesName(r)) return r;
  throw std::invalid_argument("unknown multi-UAV roles '" + name + "': expected fixed, reallocated or none");
}

std::vector<std::int64_t> ParseHidden(const std::string& text) {
  std::vector<std::int64_t> widths;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    long long w = 0;
    try {
      w = std::stoll(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || w < 1 || w > 65536)
      throw std::invalid_argument("hidden layer widths '" + text +
                                  "': expected comma-separated integers in 1..65536, e.g. 512,1024,512");
    widths.push_back(w);
  }
  if (widths.empty()) throw std::invalid_argument("hidden layer widths '" + text + "': expected at least one layer");
  return widths;
}

std::string FormatHidden(const std::vector<std::int64_t>& widths) { return fmt::format("{}", fmt::join(widths, ",")); }

}  // namespace wingman::config
