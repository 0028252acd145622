#include "rl/duel_env.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "rl/network_policy.h"
#include "sim/actions.h"
#include "sim/geometry.h"
#include "sim/matrix_game.h"
#include "sim/reward.h"
#include "sim/scripted.h"

namespace wingman::rl {

const char* RoleName(Role role) { return role == Role::kPursuit ? "pursuit" : "bait"; }

Role ParseRole(const std::string& name) {
  if (name == "pursuit") return Role::kPursuit;
  if (name == "bait") return Role::kBait;
  throw std::invalid_argument("unknown role '" + name + "': expected pursuit or bait");
}

const char* OpponentName(Opponent o) {
  switch (o) {
    case Opponent::kStraight:
      return "straight";
    case Opponent::kCircle:
      return "circle";
    case Opponent::kRandom:
      return "random";
    case Opponent::kMixed:
      return "mixed";
    case Opponent::kMatrix:
      return "matrix";
  }
  return "unknown";
}

Opponent ParseOpponent(const std::string& name) {
  for (Opponent o : {Opponent::kStraight, Opponent::kCircle, Opponent::kRandom, Opponent::kMixed, Opponent::kMatrix})
    if (name == OpponentName(o)) return o;
  throw std::invalid_argument("unknown opponent '" + name + "': expected straight, circle, random, mixed or matrix");
}

namespace {

// The smallest distance to another live UAV of the same team over the next `horizon_s` with
// both flying straight on (now, at 0 s); infinity without one.
double NearestTeammateMiss(const sim::Engagement& e, int uav, double horizon_s) {
  const sim::Uav& self = e.uav(uav);
  const sim::Vec3 p = sim::Position(self.state), v = sim::Velocity(self.state);
  const sim::Vec3 p_end{p.x + v.x * horizon_s, p.y + v.y * horizon_s, p.z + v.z * horizon_s};
  double nearest_sq = std::numeric_limits<double>::infinity();
  for (int id = 0; id < e.uav_count(); ++id) {
    const sim::Uav& other = e.uav(id);
    if (id == uav || !other.alive || other.team != self.team) continue;
    const sim::Vec3 q = sim::Position(other.state), w = sim::Velocity(other.state);
    const sim::Vec3 q_end{q.x + w.x * horizon_s, q.y + w.y * horizon_s, q.z + w.z * horizon_s};
    nearest_sq = std::min(nearest_sq, sim::ClosestApproachSq(p, p_end, q, q_end));
  }
  return std::sqrt(nearest_sq);
}

}  // namespace

float StepReward(Role role, const sim::Engagement& e, int uav, int target) {
  const sim::Fate fate = sim::FateOf(uav, e.LastStepEvents());
  const sim::UavState& u = e.uav(uav).state;
  const sim::UavState& t = e.uav(target).state;
  const sim::Model& m = e.model();
  if (role == Role::kBait) return static_cast<float>(sim::BaitReward(u, t, fate, m.bait, m.interception.range_m));
  double r = sim::PursuitReward(u, t, fate, m.pursuit, m.flight.speed_max_mps);
  if (fate == sim::Fate::kFlying && m.pursuit.teammate_clearance_m > 0.0)
    r -= sim::TeammateCrowdingCost(NearestTeammateMiss(e, uav, m.pursuit.teammate_horizon_s), m.pursuit);
  return static_cast<float>(r);
}

DuelEnv::DuelEnv(const sim::Model& model, Role role, Opponent opponent, double time_limit_s, std::uint64_t seed,
                 const DuelOptions& options)
    : model_(&model),
      role_(role),
      opponent_(opponent),
      current_(opponent),
      time_limit_s_(time_limit_s),
      seed_(seed),
      options_(options) {
  blue_[0] = std::make_unique<sim::StraightPolicy>();
  blue_[1] = std::make_unique<sim::CirclePolicy>();
  blue_[2] = std::make_unique<sim::RandomPolicy>();
  blue_[3] = std::make_unique<sim::MatrixGamePolicy>();
  for (const std::filesystem::path& file : options_.self_play_models)
    self_play_.push_back(std::make_unique<NetworkPolicy>(file, "self-play:" + file.string()));
  controls_.resize(2);
  if (options_.shield) {
    shield_ = std::make_unique<sim::SafetyShield>();
    teacher_.emplace(model, role, options_.teacher);
  }
  Reset();
}

DuelEnv::~DuelEnv() = default;

void DuelEnv::Reset() {
  const std::uint64_t episode_seed = sim::DeriveSeed(seed_, static_cast<std::uint64_t>(episode_));
  ++episode_;
  episode_reward_ = 0.0;
  current_ = opponent_;
  sim::Rng pick(sim::DeriveSeed(episode_seed, 7));
  const double scripted_share = options_.scripted_share;
  const bool scripted = opponent_ == Opponent::kMixed ||
                        (opponent_ == Opponent::kMatrix && scripted_share > 0.0 && pick.Uniform01() < scripted_share);
  if (scripted) current_ = static_cast<Opponent>(pick.UniformInt(3));
  blue_now_ = blue_[current_ == Opponent::kMatrix ? 3 : static_cast<int>(current_)].get();
  // drawn only with a pool, so that runs without one keep their episodes
  self_play_now_ = -1;
  if (current_ == Opponent::kMatrix && !self_play_.empty() && pick.Uniform01() < options_.self_play_share) {
    self_play_now_ = static_cast<int>(pick.UniformInt(self_play_.size()));
    blue_now_ = self_play_[self_play_now_].get();
  }
  engagement_ = std::make_unique<sim::Engagement>(*model_, sim::Scenario{1, 1}, time_limit_s_, episode_seed);
  blue_now_->Reset(*engagement_, sim::Team::kBlue, sim::DeriveSeed(episode_seed, 2));
  if (teacher_) teacher_->StartEpisode(episode_seed, 2);
  observation_ = sim::Observe(engagement_->uav(0).state, engagement_->uav(1).state, *model_);
}

DuelEnv::StepResult DuelEnv::Act(int action, sim::Observation& next_observation) {
  sim::Engagement& e = *engagement_;
  controls_[0] = sim::ActionControls(action);
  blue_now_->Decide(e, sim::Team::kBlue, controls_);
  e.Step(controls_);
  StepResult r;
  r.reward = StepReward(role_, e, 0, 1);
  episode_reward_ += r.reward;
  r.episode_reward = episode_reward_;
  r.done = e.done();
  r.terminal = r.done && (e.AliveCount(sim::Team::kRed) == 0 || e.AliveCount(sim::Team::kBlue) == 0);
  r.outcome = e.outcome();
  next_observation = sim::Observe(e.uav(0).state, e.uav(1).state, *model_);
  observation_ = next_observation;
  if (r.done) Reset();
  return r;
}

void DuelEnv::Observe(std::vector<float>& learners, std::vector<float>&, std::vector<float>&) const {
  learners.insert(learners.end(), observation_.begin(), observation_.end());
  learners.resize(learners.size() + sim::ObservationSize(options_.preset) - sim::kObservationSize, 0.0f);
}

EpisodeStep DuelEnv::Step(const Proposals& proposals, std::vector<Transition>& transitions) {
  if (proposals.learner.size() != 1) throw std::invalid_argument("DuelEnv::Step: one learner action expected");
  Transition& t = transitions.emplace_back();
  t.obs = ToRow(observation_);  // an extended row's blocks stay zero: no other UAV in a duel
  t.action = proposals.learner[0];
  ShieldTeacher::Decision d{t.action};
  if (shield_ && (teacher_->Shielded(0) || teacher_->Watches())) {
    shield_->Prepare(*engagement_);
    if (teacher_->Shielded(0)) {
      d = teacher_->Decide(*shield_, *engagement_, 0, t.action, proposals.learner_q, {});
      teacher_->Count(d);
    } else {
      d = teacher_->Watch(*shield_, *engagement_, 0, t.action, proposals.learner_q, {});
    }
    t.action = d.flown;
    t.refused = d.refused;
    t.preferred = d.label >= 0 ? d.label : d.preferred;  // imitation's label, else the margin's
  }
  EpisodeStep step;
  if (teacher_) {  // before Act, whose reset clears the counts
    step.shield_decisions = teacher_->counts().decisions;
    step.shield_overrides = teacher_->counts().overrides;
  }
  sim::Observation next;
  const StepResult r = Act(t.action, next);
  t.next_obs = ToRow(next);
  t.reward = r.reward;
  t.terminal = r.terminal;
  if (teacher_) {
    const ObservationRow obs = t.obs;  // t is not to be touched once another is appended
    teacher_->Teach(d, obs, transitions);
  }
  step.done = r.done;
  step.outcome = r.outcome;
  step.episode_reward = r.episode_reward;
  return step;
}

}  // namespace wingman::rl
