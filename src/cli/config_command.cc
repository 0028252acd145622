#include "cli/config_command.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/errors.h"
#include "cli/simulate.h"
#include "config/config.h"

namespace wingman::cli {

namespace {

struct ConfigOptions {
  std::filesystem::path file;
  std::vector<std::string> overrides;
};

}  // namespace

Command DeclareConfigCommand(CLI::App& app, const CommandContext&) {
  auto o = std::make_shared<ConfigOptions>();
  CLI::App* config = app.add_subcommand("config", "Print the effective settings (every key, with its unit) as TOML");
  config->add_option("--config", o->file, "TOML settings file (default: built-in defaults)");
  config->add_option("--set", o->overrides, "Override one setting: section.key=value (repeatable)");
  return {config, false, [o] {
            return ReportErrors("config", [&] {
              std::fputs(config::ToToml(ResolveSettings(o->file, o->overrides)).c_str(), stdout);
              return 0;
            });
          }};
}

}  // namespace wingman::cli
