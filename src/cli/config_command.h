// `wingman config`: the effective settings, every key with its unit, as TOML.
#pragma once

#include "cli/command.h"

namespace wingman::cli {

/// Declares `wingman config` on `app`.
Command DeclareConfigCommand(CLI::App& app, const CommandContext& context);

}  // namespace wingman::cli
