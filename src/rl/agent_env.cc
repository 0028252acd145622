#include "rl/agent_env.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "rl/duel_env.h"
#include "sim/actions.h"
#include "sim/observation.h"
#include "sim/rng.h"

namespace wingman::rl {

AgentEnv::AgentEnv(const sim::Model& model, AgentEnvConfig config, std::unique_ptr<sim::Policy> blue)
    : model_(&model),
      config_(std::move(config)),
      blue_(std::move(blue)),
      allocator_(config_.roles ? team::AllocationMode::kTableI : team::AllocationMode::kNearestPursuit) {
  if (!blue_) throw std::invalid_argument("AgentEnv: no blue policy");
  if (!(config_.time_limit_s > 0.0) || !(config_.time_limit_s <= sim::kMaxTimeLimitS))
    throw std::invalid_argument(fmt::format("time limit {} s: expected a positive number of seconds, at most {:g}",
                                            config_.time_limit_s, sim::kMaxTimeLimitS));
  for (int r = 0; r < config_.scenario.red_count; ++r) possible_agents_.push_back(r);  // reds come first
  Reset(0);
}

std::size_t AgentEnv::Index(int id) const {
  if (id < 0 || id >= static_cast<int>(possible_agents_.size()))
    throw std::out_of_range(fmt::format("UAV {} is not a red agent (expected 0..{})", id, possible_agents_.size() - 1));
  return static_cast<std::size_t>(id);
}

void AgentEnv::Reset(std::uint64_t seed) {
  seed_ = seed;
  recording_ = {};
  engagement_ = std::make_unique<sim::Engagement>(*model_, config_.scenario, config_.time_limit_s, seed,
                                                  config_.record ? &recording_ : nullptr);
  // as sim::RunEngagement resets the blue side, so that the episode is simulate's
  blue_->Reset(*engagement_, sim::Team::kBlue, sim::DeriveSeed(seed, 2));
  allocator_.Reset();
  controls_.resize(engagement_->uav_count());
  for (int i = 0; i < engagement_->uav_count(); ++i) controls_[i] = engagement_->uav(i).controls;
  const std::size_t n = possible_agents_.size();
  result_.reward.assign(n, 0.0f);
  result_.terminated.assign(n, 0);
  result_.truncated.assign(n, 0);
  result_.done = false;
  if (config_.record) {
    for (int r : possible_agents_) recording_.series_names.push_back(engagement_->UavName(r) + " reward");
    recording_.series_values.push_back(std::vector<double>(n, std::numeric_limits<double>::quiet_NaN()));
  }
  Decide();
}

void AgentEnv::Decide() {
  const sim::Engagement& e = *engagement_;
  if (config_.fixed_role) {
    assignment_.target.assign(e.uav_count(), -1);
    assignment_.role.assign(e.uav_count(), *config_.fixed_role);
    for (int r : possible_agents_)
      if (e.uav(r).alive) assignment_.target[r] = sim::NearestOpponent(e, r);
  } else {
    assignment_ = allocator_.Update(e, sim::Team::kRed);
  }
  team::ObserveAssignedTargets(e, sim::Team::kRed, assignment_, observed_, {config_.preset, config_.preset});
  const std::size_t width = observation_size();
  views_.assign(possible_agents_.size(), View{});
  agents_.clear();
  for (int role = 0; role < 2; ++role) {
    for (std::size_t k = 0; k < observed_.ids[role].size(); ++k) {
      const int id = observed_.ids[role][k];
      View& v = views_[Index(id)];
      std::copy_n(observed_.obs[role].begin() + static_cast<std::ptrdiff_t>(k * width), width, v.obs.begin());
      v.role = static_cast<sim::Role>(role);
      v.target = assignment_.target[id];
    }
  }
  for (int r : possible_agents_)
    if (views_[Index(r)].role) agents_.push_back(r);
}

const AgentEnv::StepResult& AgentEnv::Step(std::span<const int> actions) {
  sim::Engagement& e = *engagement_;
  if (e.done()) throw std::logic_error("step after the episode ended: call reset first");
  if (actions.size() != possible_agents_.size())
    throw std::invalid_argument(fmt::format("expected {} actions (one per red UAV, -1 for none), got {}",
                                            possible_agents_.size(), actions.size()));
  for (int r : possible_agents_) {
    const bool acts = std::find(agents_.begin(), agents_.end(), r) != agents_.end();
    const int a = actions[Index(r)];
    if (acts && (a < 0 || a >= sim::kActionCount))
      throw std::invalid_argument(
          fmt::format("{}: action {}, expected an integer in [0, {})", e.UavName(r), a, sim::kActionCount));
    if (!acts && a != -1)
      throw std::invalid_argument(fmt::format("{}: was removed and takes no action (got {})", e.UavName(r), a));
  }
  const double decided_at_s = e.time_s();
  for (int r : agents_) controls_[r] = sim::ActionControls(actions[Index(r)]);
  blue_->Decide(e, sim::Team::kBlue, controls_);
  if (config_.record) {
    sim::DecisionLabels labels;
    labels.t_s = decided_at_s;
    for (int i = 0; i < e.uav_count(); ++i) {
      const bool red = e.uav(i).team == sim::Team::kRed;
      labels.target.push_back(red ? views_[Index(i)].target : blue_->AssignedTarget(i));
      labels.role.push_back(red ? views_[Index(i)].role : blue_->AssignedRole(i));
    }
    recording_.labels.push_back(std::move(labels));
  }
  e.Step(controls_);

  const bool eliminated = e.AliveCount(sim::Team::kRed) == 0 || e.AliveCount(sim::Team::kBlue) == 0;
  std::fill(result_.reward.begin(), result_.reward.end(), 0.0f);
  std::fill(result_.terminated.begin(), result_.terminated.end(), 0);
  std::fill(result_.truncated.begin(), result_.truncated.end(), 0);
  for (int r : agents_) {
    const View& v = views_[Index(r)];
    result_.reward[Index(r)] = StepReward(*v.role, e, r, v.target);
    const bool removed = !e.uav(r).alive;
    result_.terminated[Index(r)] = removed || (e.done() && eliminated);
    result_.truncated[Index(r)] = !removed && e.done() && !eliminated;
  }
  if (config_.record) {
    std::vector<double> rewards(possible_agents_.size(), std::numeric_limits<double>::quiet_NaN());
    for (int r : agents_) rewards[Index(r)] = result_.reward[Index(r)];
    recording_.series_values.push_back(std::move(rewards));
  }
  result_.done = e.done();
  // an agent whose game ended this step sees it as it ended, against the target it flew at
  const std::vector<int> acted = agents_;
  const std::vector<View> flown = views_;
  if (e.done()) {
    agents_.clear();
  } else {
    Decide();
  }
  for (int r : acted) {
    if (std::find(agents_.begin(), agents_.end(), r) != agents_.end()) continue;
    View& v = views_[Index(r)];
    v = flown[Index(r)];
    v.obs.fill(0.0f);
    sim::ObserveInto(e, r, v.target, config_.preset, v.obs);
    // a UAV that just left the airspace is beyond the altitude scaling's [-1, 1]
    for (int j : {0, 4}) v.obs[j] = std::clamp(v.obs[j], -1.0f, 1.0f);
  }
  if (e.numerical_fault()) throw std::runtime_error("numerical fault: " + e.fault_message());
  return result_;
}

}  // namespace wingman::rl
