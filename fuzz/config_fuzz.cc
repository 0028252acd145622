// libFuzzer target: a TOML settings document followed by --set overrides.
// Input: TOML text, then optionally a line "---" and one override per line.
// Every input must end in settings or one ConfigError; nothing else (no other
// exception, crash, hang or sanitizer report).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "config/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find("\n---\n");
  const std::string_view toml = input.substr(0, split);
  wingman::config::Settings settings;
  try {
    wingman::config::ApplyToml(settings, toml, "fuzz.toml");
    wingman::config::Validate(settings, "fuzz.toml");
    if (split != std::string_view::npos) {
      std::string_view rest = input.substr(split + 5);
      while (!rest.empty()) {
        const std::size_t eol = rest.find('\n');
        wingman::config::ApplyOverride(settings, rest.substr(0, eol));
        rest = eol == std::string_view::npos ? std::string_view() : rest.substr(eol + 1);
      }
    }
    (void)wingman::config::ToToml(settings);
  } catch (const wingman::config::ConfigError&) {
  }
  return 0;
}
