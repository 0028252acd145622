// `wingman model`: `model info FILE` (a model's sizes and provenance) and, with
// LibTorch, `model init` (a network with seeded random weights, no training).
#pragma once

#include "cli/command.h"

namespace wingman::cli {

/// Declares `wingman model` and its subcommands on `app`.
Command DeclareModelCommand(CLI::App& app, const CommandContext& context);

}  // namespace wingman::cli
