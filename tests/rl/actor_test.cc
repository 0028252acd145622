#include "rl/actor.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <torch/torch.h>

#include "sim/actions.h"
#include "sim/observation.h"

namespace wingman::rl {
namespace {

// A network whose every Q-value is its output bias: the greedy action is `best`.
QNetwork Preferring(int best) {
  QNetwork net(sim::kObservationSize, std::vector<std::int64_t>{8}, sim::kActionCount);
  torch::NoGradGuard no_grad;
  for (auto& p : net->parameters()) p.zero_();
  net->layers().back()->bias[best] = 1.0f;
  return net;
}

// Hands out one network, as the learner's published weights would, with a new version each time it changes.
class OneNetwork final : public WeightSource {
 public:
  void Set(const QNetwork& net) {
    net_ = net;
    ++version_;
  }
  bool CopyIfNewer(std::int64_t& version, QNetwork& into) override {
    if (version == version_) return false;
    CopyParameters(net_, into);
    version = version_;
    return true;
  }

 private:
  QNetwork net_{nullptr};
  std::int64_t version_ = 0;
};

struct Recorder final : TransitionSink {
  std::vector<int> actions;
  void Add(std::span<const Transition> transitions) override {
    for (const Transition& t : transitions) actions.push_back(t.action);
  }
};

TEST(Actor, FliesTheNewestWeightsGreedily) {
  config::Settings settings;
  settings.learner.hidden = {8};
  settings.learner.algorithm = config::Algorithm::kDoubleDqn;  // one environment, its epsilon decaying ...
  settings.learner.single_env_epsilon_start = 0.0;             // ... from nothing: greedy throughout
  settings.learner.single_env_epsilon_end = 0.0;
  StageSpec stage{"test", Role::kPursuit, Opponent::kStraight, 1000, {}};
  Actor actor(settings, stage, EnvSlice::All(1), 7, FrozenNetworks{});
  OneNetwork source;
  Recorder sink;
  std::vector<EpisodeRecord> finished;
  const int first = sim::ActionIndex(sim::Direction::kLeft, sim::Throttle::kHold);
  const int second = sim::ActionIndex(sim::Direction::kClimb, sim::Throttle::kAccelerate);
  source.Set(Preferring(first));
  actor.Refresh(source);
  actor.Step(0, sink, finished);
  actor.Step(1, sink, finished);
  source.Set(Preferring(second));  // the learner published: the next step flies it
  actor.Refresh(source);
  actor.Step(2, sink, finished);
  actor.Refresh(source);  // nothing newer: the same weights
  actor.Step(3, sink, finished);
  EXPECT_EQ(sink.actions, (std::vector<int>{first, first, second, second}));
}

TEST(Actor, ATrainingShieldOverridesTheGreedyChoiceAndTheTransitionsHoldWhatWasFlown) {
  // greedy throughout, against the matrix game, flying straight on unless the shield forbids it
  auto overridden = [](bool shield) {
    config::Settings settings;
    settings.learner.hidden = {8};
    settings.learner.algorithm = config::Algorithm::kDoubleDqn;
    settings.learner.single_env_epsilon_start = 0.0;
    settings.learner.single_env_epsilon_end = 0.0;
    settings.schedule.matrix_scripted_share = 0.0;
    settings.schedule.shield = shield;
    StageSpec stage{"test", Role::kPursuit, Opponent::kMatrix, 1000, {}};
    Actor actor(settings, stage, EnvSlice::All(1), 7, FrozenNetworks{});
    OneNetwork source;
    const int straight = sim::ActionIndex(sim::Direction::kStraight, sim::Throttle::kHold);
    source.Set(Preferring(straight));
    actor.Refresh(source);
    Recorder sink;
    std::vector<EpisodeRecord> finished;
    for (int step = 0; step < 300; ++step) actor.Step(step, sink, finished);
    return static_cast<int>(
        std::count_if(sink.actions.begin(), sink.actions.end(), [&](int a) { return a != straight; }));
  };
  EXPECT_EQ(overridden(false), 0);
  EXPECT_GT(overridden(true), 0);
}

}  // namespace
}  // namespace wingman::rl
