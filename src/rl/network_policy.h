// A trained Q-network flying a team: every live UAV observes its target (the
// nearest live opponent) and takes the greedy action. The forward pass is
// rl::DenseMlp's (no LibTorch).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "rl/model_file.h"
#include "sim/observation.h"
#include "sim/policy.h"
#include "sim/shield.h"

namespace wingman::rl {

class NetworkPolicy final : public sim::Policy {
 public:
  /// Loads `model_file`; throws ModelError (missing, not a model, wrong sizes).
  /// With `shield`, Decide flies the best action the safety shield allows.
  NetworkPolicy(const std::filesystem::path& model_file, std::string spec, bool shield = false);
  ~NetworkPolicy() override;
  std::string Name() const override { return spec_; }
  void Reset(const sim::Engagement& engagement, sim::Team team, std::uint64_t seed) override;
  void Decide(const sim::Engagement& engagement, sim::Team team, std::span<sim::Controls> controls) override;
  std::optional<sim::ShieldTally> ShieldCount() const override {
    return shield_ ? std::optional(shield_->tally()) : std::nullopt;
  }
  /// Greedy actions for a batch of observations (row-major, n x the preset's width).
  std::vector<int> Act(const std::vector<float>& observations);
  /// Q-values for a batch of observations (row-major, n x 15).
  std::vector<float> QValues(const std::vector<float>& observations);
  /// The actions of UAVs `ids` (observations in the same order): greedy, or with
  /// `shield` (prepared on `engagement`) the best action it allows, deciding in
  /// order and writing each choice into `chosen` (by UAV id) for the teammates after it.
  std::vector<int> ActFor(const sim::Engagement& engagement, std::span<const int> ids,
                          const std::vector<float>& observations, sim::SafetyShield* shield, std::span<int> chosen);
  const ModelInfo& info() const { return info_; }
  /// What the network observes (its model file's input width says).
  sim::ObservationPreset preset() const { return preset_; }

 private:
  struct Network;
  std::string spec_;
  ModelInfo info_;
  std::unique_ptr<Network> net_;
  sim::ObservationPreset preset_;
  std::unique_ptr<sim::SafetyShield> shield_;  // null: pure policy
  std::vector<float> obs_;
  std::vector<int> chosen_;
};

}  // namespace wingman::rl
