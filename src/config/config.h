// Run settings from TOML presets (configs/*.toml) and --set overrides.
//
// Every key has a default (the structs' initialisers); a file only names what it
// changes. An unknown key, a wrong type or an out-of-range value is a ConfigError
// whose one-line message names the file (or the --set), the key and what was
// expected.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "config/learner.h"
#include "sim/model.h"

namespace wingman::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Everything a run is configured by.
struct Settings {
  sim::Model model;
  LearnerConfig learner;
  ScheduleConfig schedule;
};

/// One configurable key.
struct Field {
  /// A setting written as a string and stored typed (an enum, a list): `set`
  /// parses and throws std::invalid_argument naming what was expected; `get`
  /// writes it back as the config reads it.
  struct Text {
    std::function<std::string(const Settings&)> get;
    std::function<void(Settings&, const std::string&)> set;
  };
  using Ref = std::variant<std::function<double&(Settings&)>, std::function<std::int64_t&(Settings&)>,
                           std::function<bool&(Settings&)>, Text>;
  std::string key;  // dotted: "flight.gravity_mps2"
  std::string doc;  // one line, with the unit
  Ref ref;
  double min = 0.0;  // inclusive bounds on the value as written (numbers only)
  double max = 0.0;
  double scale = 1.0;                // stored = written * scale (degrees in files, radians inside)
  std::vector<std::string> choices;  // allowed strings (empty: any)
};

/// The schema: every key, in documentation order.
const std::vector<Field>& Fields();

/// The largest config file LoadSettings reads, bytes.
inline constexpr std::uintmax_t kMaxConfigBytes = 1 << 20;

/// Defaults overlaid with the TOML file at `path` (a regular file of at most
/// kMaxConfigBytes).
Settings LoadSettings(const std::filesystem::path& path);
/// Overlays a TOML document (for tests and embedded presets); `origin` names it in errors.
void ApplyToml(Settings& settings, std::string_view toml_text, std::string_view origin);
/// Applies one "section.key=value" override (--set).
void ApplyOverride(Settings& settings, std::string_view assignment);
/// Checks the relations between keys (e.g. speed_min < speed_max); throws ConfigError.
void Validate(const Settings& settings, std::string_view origin);
/// The effective settings as a TOML document, every key written (for run outputs).
std::string ToToml(const Settings& settings);

}  // namespace wingman::config
