#include "rl/shield_teacher.h"

#include <algorithm>

#include "rl/training_env.h"
#include "sim/rng.h"

namespace wingman::rl {

ShieldTeacher::ShieldTeacher(const sim::Model& model, Role role, const config::TeacherConfig& config)
    : role_(role),
      config_(config),
      r_intercepted_(role == Role::kPursuit ? model.pursuit.r_intercepted : model.bait.r_intercepted),
      r_punish_(role == Role::kPursuit ? model.pursuit.r_punish : model.bait.r_punish) {}

void ShieldTeacher::StartEpisode(std::uint64_t episode_seed, int uavs) {
  counts_ = {};
  shielded_.assign(static_cast<std::size_t>(uavs), 1);
  if (probability_ >= 1.0) return;  // no draw: a run without annealing keeps its episodes
  sim::Rng draw(sim::DeriveSeed(episode_seed, 11));
  for (std::uint8_t& s : shielded_) s = draw.Uniform01() < probability_ ? 1 : 0;
}

ShieldTeacher::Decision ShieldTeacher::Decide(sim::SafetyShield& shield, const sim::Engagement& engagement, int id,
                                              int proposed, std::span<const float> q, std::span<const int> chosen) {
  Decision d;
  d.flown = ShieldedAction(shield, engagement, id, proposed, q, chosen);
  if (d.flown != proposed) {
    d.refused = proposed;
    d.preferred = d.flown;
    d.kind = shield.Kind(engagement, id, proposed, chosen);
  }
  if (config_.label_every_decision) {
    // the proposal was the network's first choice unless it explored: then the
    // shield's choice for it is the label; otherwise decide again on the ranking alone
    const bool greedy =
        q.size() == sim::kActionCount && static_cast<int>(std::max_element(q.begin(), q.end()) - q.begin()) == proposed;
    d.label = greedy || q.size() != sim::kActionCount ? d.flown : shield.Decide(engagement, id, q, chosen);
  }
  return d;
}

ShieldTeacher::Decision ShieldTeacher::Watch(sim::SafetyShield& shield, const sim::Engagement& engagement, int id,
                                             int proposed, std::span<const float> q, std::span<const int> chosen) {
  Decision d = Decide(shield, engagement, id, proposed, q, chosen);
  d.flown = proposed;
  return d;
}

float ShieldTeacher::LessonReward(sim::ThreatKind kind) const {
  switch (kind) {
    case sim::ThreatKind::kIntercepted:
      return static_cast<float>(r_intercepted_);
    case sim::ThreatKind::kCrash:
      return static_cast<float>(r_punish_);
    case sim::ThreatKind::kMargin:
      return static_cast<float>(config_.margin_refusal_reward);
    case sim::ThreatKind::kNone:
      break;
  }
  return 0.0f;
}

void ShieldTeacher::Teach(const Decision& d, const ObservationRow& obs, std::vector<Transition>& transitions) const {
  // a proposal refused only because a less threatened one existed among unsafe
  // ones carries no prediction of its own (kNone): no lesson
  // nor a proposal flown anyway (watched, teacher.shadow): its own transition holds what it led to
  if (!config_.lesson || d.refused < 0 || d.refused == d.flown || d.kind == sim::ThreatKind::kNone) return;
  if (config_.lesson_threats == config::LessonThreats::kCrashes && d.kind != sim::ThreatKind::kCrash) return;
  Transition& t = transitions.emplace_back();
  t.obs = obs;
  t.action = d.refused;
  t.reward = LessonReward(d.kind);
  t.terminal = true;  // next_obs stays zero: never bootstrapped
}

double ShieldProbability(const config::TeacherConfig& config, std::int64_t steps, std::int64_t stage_steps) {
  if (config.anneal_fraction <= 0.0 || stage_steps <= 0) return 1.0;
  const double end = config.anneal_fraction * static_cast<double>(stage_steps);
  return std::max(0.0, 1.0 - static_cast<double>(steps) / end);
}

}  // namespace wingman::rl
