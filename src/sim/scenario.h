// Team sizes of an engagement, parsed from "NvM".
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace wingman::sim {

struct Scenario {
  int red_count = 1;
  int blue_count = 1;
  std::string Name() const;  // "2v2"
};

inline constexpr int kMaxTeamSize = 16;

/// Parses "NvM" with 1 <= N, M <= kMaxTeamSize; throws std::invalid_argument
/// naming the text and the expected form.
Scenario ParseScenario(std::string_view text);
/// Parses a comma-separated list "2v1,2v2"; throws std::invalid_argument on an
/// empty list or a bad entry.
std::vector<Scenario> ParseScenarioList(std::string_view text);
/// The list as ParseScenarioList reads it: "2v1,2v2".
std::string ScenarioListName(const std::vector<Scenario>& scenarios);

}  // namespace wingman::sim
