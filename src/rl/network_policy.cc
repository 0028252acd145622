#include "rl/network_policy.h"

#include <algorithm>

#include "rl/dense_mlp.h"
#include "rl/weights_file.h"
#include "sim/actions.h"
#include "sim/observation.h"

namespace wingman::rl {

struct NetworkPolicy::Network {
  const DenseMlp q;
};

namespace {

DenseMlp LoadNetwork(const std::filesystem::path& file, ModelInfo& info) {
  const Weights w = LoadWeights(file, kAnyObservationPreset, sim::kActionCount);
  info = w.info;
  return DenseMlp(w);
}

}  // namespace

NetworkPolicy::NetworkPolicy(const std::filesystem::path& model_file, std::string spec, bool shield)
    : spec_(std::move(spec)),
      net_(std::make_unique<Network>(Network{LoadNetwork(model_file, info_)})),
      preset_(sim::PresetOfSize(info_.inputs).value()),
      shield_(shield ? std::make_unique<sim::SafetyShield>() : nullptr) {}

NetworkPolicy::~NetworkPolicy() = default;

std::vector<int> NetworkPolicy::Act(const std::vector<float>& observations) {
  std::vector<float> q;
  std::vector<int> actions;
  GreedyActions(net_->q, observations, observations.size() / static_cast<std::size_t>(info_.inputs), q, actions);
  return actions;
}

std::vector<float> NetworkPolicy::QValues(const std::vector<float>& observations) {
  const std::size_t n = observations.size() / static_cast<std::size_t>(info_.inputs);
  std::vector<float> q(n * sim::kActionCount);
  net_->q.Forward(observations, n, q);
  return q;
}

std::vector<int> NetworkPolicy::ActFor(const sim::Engagement& e, std::span<const int> ids,
                                       const std::vector<float>& observations, sim::SafetyShield* shield,
                                       std::span<int> chosen) {
  if (shield == nullptr) return Act(observations);
  const std::vector<float> q = QValues(observations);
  std::vector<int> actions(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const std::span<const float> row(q.data() + k * sim::kActionCount, sim::kActionCount);
    actions[k] = shield->Decide(e, ids[k], row, chosen);
    chosen[ids[k]] = actions[k];
  }
  return actions;
}

void NetworkPolicy::Reset(const sim::Engagement&, sim::Team, std::uint64_t) {
  if (shield_) shield_->ResetTally();
}

void NetworkPolicy::Decide(const sim::Engagement& e, sim::Team team, std::span<sim::Controls> controls) {
  obs_.clear();
  std::vector<int> ids;
  for (int id = 0; id < e.uav_count(); ++id) {
    if (e.uav(id).team != team || !e.uav(id).alive) continue;
    const int target = sim::NearestOpponent(e, id);
    if (target < 0) continue;
    const std::size_t at = obs_.size();
    obs_.resize(at + sim::ObservationSize(preset_));
    sim::ObserveInto(e, id, target, preset_, std::span<float>(obs_).subspan(at));
    ids.push_back(id);
  }
  if (ids.empty()) return;
  if (shield_) shield_->Prepare(e);
  chosen_.assign(e.uav_count(), -1);
  const std::vector<int> actions = ActFor(e, ids, obs_, shield_.get(), chosen_);
  for (std::size_t k = 0; k < ids.size(); ++k) controls[ids[k]] = sim::ActionControls(actions[k]);
}

}  // namespace wingman::rl
