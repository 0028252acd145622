#include "sim/scenario.h"

#include <algorithm>
#include <charconv>
#include <stdexcept>
#include <string>

namespace wingman::sim {

std::string Scenario::Name() const { return std::to_string(red_count) + "v" + std::to_string(blue_count); }

namespace {

bool ParseCount(std::string_view text, int& out) {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && ptr == end && out >= 1 && out <= kMaxTeamSize;
}

}  // namespace

Scenario ParseScenario(std::string_view text) {
  const auto v = text.find('v');
  Scenario s;
  if (v == std::string_view::npos || !ParseCount(text.substr(0, v), s.red_count) ||
      !ParseCount(text.substr(v + 1), s.blue_count)) {
    throw std::invalid_argument("unknown scenario '" + std::string(text) +
                                "': expected NvM with red count N and blue count M in 1.." +
                                std::to_string(kMaxTeamSize) + ", e.g. 2v1, 2v2, 3v2");
  }
  return s;
}

std::vector<Scenario> ParseScenarioList(std::string_view text) {
  std::vector<Scenario> list;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    list.push_back(ParseScenario(text.substr(start, comma - start)));
    start = comma + 1;
  }
  return list;
}

std::string ScenarioListName(const std::vector<Scenario>& scenarios) {
  std::string names;
  for (const Scenario& s : scenarios) names += (names.empty() ? "" : ",") + s.Name();
  return names;
}

}  // namespace wingman::sim
