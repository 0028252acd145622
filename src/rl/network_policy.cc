#include "rl/network_policy.h"

#include <ATen/Parallel.h>
#include <torch/torch.h>

#include "rl/learner.h"
#include "sim/actions.h"
#include "sim/observation.h"

namespace wingman::rl {

struct NetworkPolicy::Network {
  QNetwork q;
};

NetworkPolicy::NetworkPolicy(const std::filesystem::path& model_file, std::string spec, bool shield)
    : spec_(std::move(spec)),
      net_(std::make_unique<Network>(Network{LoadModel(model_file, &info_)})),
      shield_(shield ? std::make_unique<sim::SafetyShield>() : nullptr) {}

NetworkPolicy::~NetworkPolicy() = default;

std::vector<int> NetworkPolicy::Act(const std::vector<float>& observations) {
  torch::NoGradGuard no_grad;
  const auto n = static_cast<std::int64_t>(observations.size() / sim::kObservationSize);
  const torch::Tensor q =
      net_->q->forward(torch::from_blob(const_cast<float*>(observations.data()), {n, sim::kObservationSize}));
  const torch::Tensor best = q.argmax(1).contiguous();
  return std::vector<int>(best.data_ptr<std::int64_t>(), best.data_ptr<std::int64_t>() + n);
}

std::vector<float> NetworkPolicy::QValues(const std::vector<float>& observations) {
  torch::NoGradGuard no_grad;
  const auto n = static_cast<std::int64_t>(observations.size() / sim::kObservationSize);
  const torch::Tensor q =
      net_->q->forward(torch::from_blob(const_cast<float*>(observations.data()), {n, sim::kObservationSize}))
          .contiguous();
  return std::vector<float>(q.data_ptr<float>(), q.data_ptr<float>() + q.numel());
}

std::vector<int> NetworkPolicy::ActFor(const sim::Engagement& e, std::span<const int> ids,
                                       const std::vector<float>& observations, sim::SafetyShield* shield,
                                       std::span<int> chosen) {
  if (shield == nullptr) return Act(observations);
  const std::vector<float> q = QValues(observations);
  std::vector<int> actions(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const std::span<const float> row(q.data() + k * sim::kActionCount, sim::kActionCount);
    actions[k] = sim::SafetyShield::Choose(row, shield->Threats(e, ids[k], chosen));
    chosen[ids[k]] = actions[k];
  }
  return actions;
}

void NetworkPolicy::Decide(const sim::Engagement& e, sim::Team team, std::span<sim::Controls> controls) {
  obs_.clear();
  std::vector<int> ids;
  for (int id = 0; id < e.uav_count(); ++id) {
    if (e.uav(id).team != team || !e.uav(id).alive) continue;
    const int target = sim::NearestOpponent(e, id);
    if (target < 0) continue;
    const sim::Observation o = sim::Observe(e.uav(id).state, e.uav(target).state, e.model());
    obs_.insert(obs_.end(), o.begin(), o.end());
    ids.push_back(id);
  }
  if (ids.empty()) return;
  if (shield_) shield_->Prepare(e);
  chosen_.assign(e.uav_count(), -1);
  const std::vector<int> actions = ActFor(e, ids, obs_, shield_.get(), chosen_);
  for (std::size_t k = 0; k < ids.size(); ++k) controls[ids[k]] = sim::ActionControls(actions[k]);
}

}  // namespace wingman::rl
