// A Q-network to and from a model file (rl/weights_file.h), and the checks that
// a loaded network fits what the settings expect.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "rl/model_file.h"
#include "rl/q_network.h"
#include "rl/weights_file.h"

namespace wingman::rl {

/// A hash of the network's weights (bit-exact): equal on every rank of a
/// data-parallel job whose ranks stayed in step.
std::uint64_t WeightsChecksum(const QNetwork& network);

/// The network's description and parameters as a weights file holds them.
Weights WeightsOf(const QNetwork& network, const std::string& role);
/// Writes `network` as a weights file, with `provenance` (rl/provenance.h) when given.
void SaveModel(const QNetwork& network, const std::string& role, const std::filesystem::path& file,
               const std::string& provenance = {});
/// Loads a model file; throws ModelError with one line naming the file and what
/// was expected (missing, not a Wingman model, wrong observation/action size).
QNetwork LoadModel(const std::filesystem::path& file, ModelInfo* info = nullptr);
/// `network` with `inputs` >= its own inputs: the first layer's weights for the
/// added inputs are zero, so it computes the same Q-values whatever they hold
/// (how a paper-preset model starts an extended-preset learner).
QNetwork WidenInputs(const QNetwork& network, std::int64_t inputs);
/// Throws ModelError unless `network` has the widths `hidden` (from the config).
void CheckArchitecture(const QNetwork& network, const std::vector<std::int64_t>& hidden,
                       const std::filesystem::path& origin);

}  // namespace wingman::rl
