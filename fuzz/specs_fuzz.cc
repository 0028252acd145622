// libFuzzer target: the texts users type for scenarios, scenario lists, policy
// specs and numbers. Each either parses or throws its one documented error type.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "cli/errors.h"
#include "cli/policy_spec.h"
#include "config/strict_number.h"
#include "sim/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const wingman::sim::Scenario s = wingman::sim::ParseScenario(text);
    if (s.red_count < 1 || s.blue_count < 1 || s.red_count > wingman::sim::kMaxTeamSize ||
        s.blue_count > wingman::sim::kMaxTeamSize)
      __builtin_trap();  // a scenario outside the documented bounds got through
  } catch (const std::invalid_argument&) {
  }
  try {
    (void)wingman::sim::ParseScenarioList(text);
  } catch (const std::invalid_argument&) {
  }
  try {
    (void)wingman::cli::ParsePolicySpec(text, "--red");
  } catch (const wingman::cli::UsageError&) {
  }
  if (const auto v = wingman::config::ParseDecimalNumber(text)) {
    if (!(*v == *v)) __builtin_trap();  // NaN must never parse
  }
  (void)wingman::config::ParseDecimalInteger(text);
  (void)wingman::config::ParseDecimalUnsigned(text);
  return 0;
}
