#include "rl/team_env.h"

#include <algorithm>
#include <stdexcept>

#include "sim/actions.h"
#include "sim/matrix_game.h"
#include "sim/observation.h"

namespace wingman::rl {

TeamEnv::TeamEnv(const sim::Model& model, Role trained, std::vector<sim::Scenario> scenarios, double time_limit_s,
                 std::uint64_t seed, const TeamEnvOptions& options)
    : model_(&model),
      trained_(trained),
      scenarios_(std::move(scenarios)),
      time_limit_s_(time_limit_s),
      seed_(seed),
      options_(options),
      blue_(std::make_unique<sim::MatrixGamePolicy>()),
      allocator_(options.allocation),
      shield_(options.shield ? std::make_unique<sim::SafetyShield>() : nullptr) {
  if (scenarios_.empty()) throw std::invalid_argument("the multi-UAV environment needs at least one scenario");
  if (shield_) teacher_.emplace(model, trained, options.teacher);
  Reset();
}

void TeamEnv::Reset() {
  const std::uint64_t episode_seed = sim::DeriveSeed(seed_, static_cast<std::uint64_t>(episode_));
  ++episode_;
  episode_reward_ = 0.0;
  sim::Rng pick(sim::DeriveSeed(episode_seed, 7));
  const sim::Scenario scenario = scenarios_[pick.UniformInt(scenarios_.size())];
  engagement_ = std::make_unique<sim::Engagement>(*model_, scenario, time_limit_s_, episode_seed);
  blue_->Reset(*engagement_, sim::Team::kBlue, sim::DeriveSeed(episode_seed, 2));
  if (teacher_) teacher_->StartEpisode(episode_seed, engagement_->uav_count());
  allocator_.Reset();
  controls_.assign(engagement_->uav_count(), sim::Controls{});
  designated_ = -1;
  Allocate();
  learners_at_start_ = static_cast<int>(learners().size());
}

void TeamEnv::Allocate() {
  assignment_ = allocator_.Update(*engagement_, sim::Team::kRed);
  team::ObserveAssignedTargets(*engagement_, sim::Team::kRed, assignment_, observed_, options_.presets);
  // the trained role's UAVs: all learners, or the designated one and its fellows
  const int l = static_cast<int>(trained_);
  const std::vector<int>& ids = observed_.ids[l];
  if (options_.single_learner && designated_ < 0 && !ids.empty()) designated_ = ids.front();
  const auto width = static_cast<std::ptrdiff_t>(sim::ObservationSize(options_.presets[l]));
  learner_ids_.clear();
  fellow_ids_.clear();
  learner_obs_.clear();
  fellow_obs_.clear();
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const bool fellow = options_.single_learner && ids[k] != designated_;
    (fellow ? fellow_ids_ : learner_ids_).push_back(ids[k]);
    const auto row = observed_.obs[l].begin() + static_cast<std::ptrdiff_t>(k) * width;
    std::vector<float>& into = fellow ? fellow_obs_ : learner_obs_;
    into.insert(into.end(), row, row + width);
  }
}

void TeamEnv::Observe(std::vector<float>& learners, std::vector<float>& partners, std::vector<float>& fellows) const {
  const int l = static_cast<int>(trained_);
  learners.insert(learners.end(), learner_obs_.begin(), learner_obs_.end());
  partners.insert(partners.end(), observed_.obs[1 - l].begin(), observed_.obs[1 - l].end());
  fellows.insert(fellows.end(), fellow_obs_.begin(), fellow_obs_.end());
}

void TeamEnv::Shield(const Proposals& p) {
  const sim::Engagement& e = *engagement_;
  const int l = static_cast<int>(trained_);
  const std::span<const int> proposed[3] = {p.learner, p.partner, p.fellow};
  const std::span<const float> q[3] = {p.learner_q, p.partner_q, p.fellow_q};
  const std::vector<int>* ids[3] = {&learner_ids_, &partners(), &fellow_ids_};
  for (int g = 0; g < 3; ++g) flown_[g].assign(proposed[g].begin(), proposed[g].end());
  learner_decisions_.assign(learner_ids_.size(), {});
  shield_->Prepare(e);
  chosen_.assign(e.uav_count(), -1);
  static constexpr int kTrainedGroups[] = {0, 2}, kPartnerGroups[] = {1};  // the groups a role's UAVs are in
  for (int r = 0; r < 2; ++r) {  // pursuers first, then baits, as TeamPolicy flies them
    for (const int id : observed_.ids[r]) {
      for (const int g : r == l ? std::span<const int>(kTrainedGroups) : std::span<const int>(kPartnerGroups)) {
        const auto at = std::find(ids[g]->begin(), ids[g]->end(), id);
        if (at == ids[g]->end()) continue;
        const auto k = static_cast<std::size_t>(at - ids[g]->begin());
        const std::span<const float> row = q[g].size() >= (k + 1) * sim::kActionCount
                                               ? q[g].subspan(k * sim::kActionCount, sim::kActionCount)
                                               : std::span<const float>{};
        // a red flying this episode alone (annealing) flies its proposal, which
        // the shielded teammates after it avoid
        ShieldTeacher::Decision d{proposed[g][k]};
        if (teacher_->Shielded(id)) {
          d = teacher_->Decide(*shield_, e, id, proposed[g][k], row, chosen_);
          if (g == 0) teacher_->Count(d);
        } else if (g == 0 && teacher_->Watches()) {
          d = teacher_->Watch(*shield_, e, id, proposed[g][k], row, chosen_);
        }
        if (g == 0) learner_decisions_[k] = d;
        flown_[g][k] = d.flown;
        chosen_[id] = d.flown;
      }
    }
  }
}

EpisodeStep TeamEnv::Step(const Proposals& proposals, std::vector<Transition>& transitions) {
  sim::Engagement& e = *engagement_;
  const std::vector<int>& learner_ids = learners();
  const std::vector<int>& partner_ids = partners();
  if (proposals.learner.size() != learner_ids.size() || proposals.partner.size() != partner_ids.size() ||
      proposals.fellow.size() != fellow_ids_.size())
    throw std::invalid_argument("TeamEnv::Step: one action per learner, per partner and per fellow expected");
  // unshielded, the proposals fly as they are (no copy on the actor's step)
  if (shield_) Shield(proposals);
  const std::span<const int> learner_actions = shield_ ? std::span<const int>(flown_[0]) : proposals.learner;
  const std::span<const int> partner_actions = shield_ ? std::span<const int>(flown_[1]) : proposals.partner;
  const std::span<const int> fellow_actions = shield_ ? std::span<const int>(flown_[2]) : proposals.fellow;
  std::fill(controls_.begin(), controls_.end(), sim::Controls{});
  for (std::size_t k = 0; k < learner_ids.size(); ++k)
    controls_[learner_ids[k]] = sim::ActionControls(learner_actions[k]);
  for (std::size_t k = 0; k < partner_ids.size(); ++k)
    controls_[partner_ids[k]] = sim::ActionControls(partner_actions[k]);
  for (std::size_t k = 0; k < fellow_ids_.size(); ++k)
    controls_[fellow_ids_[k]] = sim::ActionControls(fellow_actions[k]);
  blue_->Decide(e, sim::Team::kBlue, controls_);
  e.Step(controls_);

  const bool eliminated = e.done() && (e.AliveCount(sim::Team::kRed) == 0 || e.AliveCount(sim::Team::kBlue) == 0);
  double step_reward = 0.0;
  const sim::ObservationPreset preset = options_.presets[static_cast<int>(trained_)];
  const std::size_t width = sim::ObservationSize(preset);
  for (std::size_t k = 0; k < learner_ids.size(); ++k) {
    const int id = learner_ids[k];
    const int target = assignment_.target[id];
    Transition& t = transitions.emplace_back();
    std::copy_n(learner_obs_.begin() + static_cast<std::ptrdiff_t>(k * width), width, t.obs.begin());
    t.action = learner_actions[k];
    t.reward = StepReward(trained_, e, id, target);
    sim::ObserveInto(e, id, target, preset, t.next_obs);
    t.terminal = eliminated || !e.uav(id).alive || !e.uav(target).alive;
    step_reward += t.reward;
    if (shield_) {
      t.refused = learner_decisions_[k].refused;
      const ShieldTeacher::Decision& d = learner_decisions_[k];
      t.preferred = d.label >= 0 ? d.label : d.preferred;  // imitation's label, else the margin's
      const ObservationRow obs = t.obs;                    // t is not to be touched once another is appended
      teacher_->Teach(learner_decisions_[k], obs, transitions);
    }
  }
  episode_reward_ += step_reward / std::max(1, learners_at_start_);

  EpisodeStep r;
  r.episode_reward = episode_reward_;
  r.outcome = e.outcome();
  if (teacher_) {
    r.shield_decisions = teacher_->counts().decisions;
    r.shield_overrides = teacher_->counts().overrides;
  }
  if (!e.done()) Allocate();
  r.done = e.done() || learners().empty();
  if (r.done) Reset();
  return r;
}

}  // namespace wingman::rl
