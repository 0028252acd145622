#include "config/config.h"

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "config/strict_number.h"
#include "sim/engagement.h"
#include "sim/scenario.h"

namespace wingman::config {

namespace {

using sim::kDegToRad;

// One constructor for every field kind; the typed wrappers below only name the kind.
Field MakeField(std::string key, std::string doc, Field::Ref ref, double min, double max, double scale,
                std::vector<std::string> choices) {
  Field f;
  f.key = std::move(key);
  f.doc = std::move(doc);
  f.ref = std::move(ref);
  f.min = min;
  f.max = max;
  f.scale = scale;
  f.choices = std::move(choices);
  return f;
}

Field Number(std::string key, std::string doc, std::function<double&(Settings&)> ref, double min, double max,
             double scale = 1.0) {
  return MakeField(std::move(key), std::move(doc), std::move(ref), min, max, scale, {});
}

Field Integer(std::string key, std::string doc, std::function<std::int64_t&(Settings&)> ref, double min, double max) {
  return MakeField(std::move(key), std::move(doc), std::move(ref), min, max, 1.0, {});
}

Field Text(std::string key, std::string doc, Field::Text text, std::vector<std::string> choices = {}) {
  return MakeField(std::move(key), std::move(doc), std::move(text), 0.0, 0.0, 1.0, std::move(choices));
}

// A text key whose value names one member of an enum: `names` pairs each member
// with its name, which are also the key's only choices.
template <class E>
Field Choice(std::string key, std::string doc, std::function<E&(Settings&)> ref,
             std::vector<std::pair<E, std::string>> names) {
  std::vector<std::string> choices;
  for (const auto& [value, name] : names) choices.push_back(name);
  Field::Text text{[ref, names](const Settings& s) {
                     const E value = ref(const_cast<Settings&>(s));
                     for (const auto& [v, name] : names)
                       if (v == value) return name;
                     return std::string("unknown");
                   },
                   [ref, names](Settings& s, const std::string& given) {
                     for (const auto& [v, name] : names)
                       if (name == given) ref(s) = v;
                   }};
  return Text(std::move(key), std::move(doc), std::move(text), std::move(choices));
}
#define WINGMAN_ENUM(type, expr) std::function<type&(Settings&)>([](Settings& s) -> type& { return s.expr; })

Field Boolean(std::string key, std::string doc, std::function<bool&(Settings&)> ref) {
  return MakeField(std::move(key), std::move(doc), std::move(ref), 0.0, 0.0, 1.0, {});
}

// A comma-separated list of file names; "" is the empty list.
constexpr std::size_t kMaxListEntries = 16;
std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  if (text.empty()) return out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    const auto first = item.find_first_not_of(' '), last = item.find_last_not_of(' ');
    if (first == std::string::npos)
      throw std::invalid_argument(fmt::format("an empty entry in '{}' (expected comma-separated file names)", text));
    out.push_back(item.substr(first, last - first + 1));
  }
  if (text.back() == ',')
    throw std::invalid_argument(fmt::format("an empty entry in '{}' (expected comma-separated file names)", text));
  if (out.size() > kMaxListEntries)
    throw std::invalid_argument(
        fmt::format("{} entries in '{}' (expected at most {})", out.size(), text, kMaxListEntries));
  return out;
}

std::string JoinList(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ",") + item;
  return out;
}

#define WINGMAN_BOOL(expr) [](Settings& s) -> bool& { return s.expr; }
#define WINGMAN_INT(expr) [](Settings& s) -> std::int64_t& { return s.expr; }
#define WINGMAN_REF(expr) [](Settings& s) -> double& { return s.expr; }

std::vector<Field> BuildFields() {
  constexpr double kBig = 1e9;
  std::vector<Field> f;
  // [flight]
  f.push_back(Number("flight.gravity_mps2", "gravity, m/s^2", WINGMAN_REF(model.flight.gravity_mps2), 0.1, 100));
  f.push_back(Number("flight.substep_s", "RK4 substep, s", WINGMAN_REF(model.flight.substep_s), 1e-3, 1.0));
  f.push_back(Number("flight.decision_period_s", "controls held this long, s",
                     WINGMAN_REF(model.flight.decision_period_s), 0.01, 10.0));
  f.push_back(
      Number("flight.speed_min_mps", "lower speed clamp, m/s", WINGMAN_REF(model.flight.speed_min_mps), 1.0, 2000.0));
  f.push_back(Number("flight.speed_max_mps", "upper speed clamp (and V_max of r_v), m/s",
                     WINGMAN_REF(model.flight.speed_max_mps), 1.0, 2000.0));
  f.push_back(Number("flight.pitch_limit_deg", "|gamma| clamp, degrees", WINGMAN_REF(model.flight.pitch_limit_rad), 1.0,
                     89.0, kDegToRad));
  // [airspace]
  f.push_back(Number("airspace.altitude_min_m", "floor; at or below it a UAV is destroyed, m",
                     WINGMAN_REF(model.airspace.altitude_min_m), -kBig, kBig));
  f.push_back(Number("airspace.altitude_max_m", "ceiling; at or above it a UAV is destroyed, m",
                     WINGMAN_REF(model.airspace.altitude_max_m), -kBig, kBig));
  f.push_back(Number("airspace.collision_distance_m", "two live UAVs closer than this both die, m",
                     WINGMAN_REF(model.airspace.collision_distance_m), 0.0, 10000.0));
  // [interception]
  f.push_back(Number("interception.antenna_train_max_deg", "alpha_U must be below this, degrees",
                     WINGMAN_REF(model.interception.antenna_train_max_rad), 0.0, 180.0, kDegToRad));
  f.push_back(Number("interception.aspect_max_deg", "alpha_T must be below this, degrees",
                     WINGMAN_REF(model.interception.aspect_max_rad), 0.0, 180.0, kDegToRad));
  f.push_back(Number("interception.range_m", "d must be below this, m", WINGMAN_REF(model.interception.range_m), 0.0,
                     100000.0));
  f.push_back(
      Boolean("interception.at_decisions_only",
              "true: interceptions are judged only at decision instants (the literal paper), not after every substep",
              WINGMAN_BOOL(model.interception.at_decisions_only)));
  // [outcome]
  f.push_back(Boolean(
      "outcome.interceptions_only",
      "true: a side wins only by intercepting every opponent; collisions and airspace exits win and lose nothing",
      WINGMAN_BOOL(model.outcome.interceptions_only)));
  // [init]
  f.push_back(Number("init.red_altitude_m", "altitude of red UAV 0 (and the box centre), m",
                     WINGMAN_REF(model.init.red_altitude_m), -kBig, kBig));
  f.push_back(Number("init.red_spacing_m", "abreast spacing of the red UAVs, m", WINGMAN_REF(model.init.red_spacing_m),
                     0.0, 100000.0));
  f.push_back(Number("init.box_x_m", "blue spawn box, east-west size, m", WINGMAN_REF(model.init.box_x_m), 0.0, 1e6));
  f.push_back(Number("init.box_y_m", "blue spawn box, north-south size, m", WINGMAN_REF(model.init.box_y_m), 0.0, 1e6));
  f.push_back(Number("init.box_z_m", "blue spawn box, height, m", WINGMAN_REF(model.init.box_z_m), 0.0, 1e6));
  f.push_back(
      Number("init.vacuum_x_m", "vacuum zone, east-west size, m", WINGMAN_REF(model.init.vacuum_x_m), 0.0, 1e6));
  f.push_back(
      Number("init.vacuum_y_m", "vacuum zone, north-south size, m", WINGMAN_REF(model.init.vacuum_y_m), 0.0, 1e6));
  f.push_back(Number("init.vacuum_z_m", "vacuum zone, height, m", WINGMAN_REF(model.init.vacuum_z_m), 0.0, 1e6));
  f.push_back(
      Number("init.speed_mps", "initial speed of every UAV, m/s", WINGMAN_REF(model.init.speed_mps), 1.0, 2000.0));
  f.push_back(Number("init.min_separation_m", "blue draws closer than this to another UAV are redrawn, m",
                     WINGMAN_REF(model.init.min_separation_m), 0.0, 10000.0));
  // [reward.pursuit]
  f.push_back(Number("reward.pursuit.w_angle", "w1, weight of r_p", WINGMAN_REF(model.pursuit.w_angle), -100, 100));
  f.push_back(
      Number("reward.pursuit.w_distance", "w2, weight of r_d", WINGMAN_REF(model.pursuit.w_distance), -100, 100));
  f.push_back(
      Number("reward.pursuit.w_velocity", "w3, weight of r_v", WINGMAN_REF(model.pursuit.w_velocity), -100, 100));
  f.push_back(
      Number("reward.pursuit.d_opt_m", "objective distance of r_d, m", WINGMAN_REF(model.pursuit.d_opt_m), 0.0, 1e6));
  f.push_back(Number("reward.pursuit.d0_m", "distance constant of r_d, m", WINGMAN_REF(model.pursuit.d0_m), 1.0, 1e6));
  f.push_back(Number("reward.pursuit.r_intercept", "r_final for intercepting", WINGMAN_REF(model.pursuit.r_intercept),
                     -1000, 1000));
  f.push_back(Number("reward.pursuit.r_intercepted", "r_final for being intercepted",
                     WINGMAN_REF(model.pursuit.r_intercepted), -1000, 1000));
  f.push_back(Number("reward.pursuit.r_punish", "r_punish for collision or leaving the airspace",
                     WINGMAN_REF(model.pursuit.r_punish), -1000, 1000));
  f.push_back(Number("reward.pursuit.teammate_clearance_m",
                     "while flying, a pursuer loses teammate_penalty x (1 - d / this), d below this the nearest a "
                     "live teammate comes (see teammate_horizon_s); 0: off (the paper), m",
                     WINGMAN_REF(model.pursuit.teammate_clearance_m), 0.0, 1e5));
  f.push_back(Number("reward.pursuit.teammate_penalty",
                     "the crowding cost's weight at d = 0 (see teammate_clearance_m)",
                     WINGMAN_REF(model.pursuit.teammate_penalty), 0.0, 100));
  f.push_back(Number("reward.pursuit.teammate_horizon_s",
                     "the crowding cost's d: the nearest a teammate comes within this long, both flying straight "
                     "(0: the distance now), s",
                     WINGMAN_REF(model.pursuit.teammate_horizon_s), 0.0, 60));
  // [reward.bait]
  f.push_back(Number("reward.bait.w_angle", "w1, weight of r_p", WINGMAN_REF(model.bait.w_angle), -100, 100));
  f.push_back(Number("reward.bait.w_distance", "w2, weight of r_d", WINGMAN_REF(model.bait.w_distance), -100, 100));
  f.push_back(Number("reward.bait.alpha_opt_deg", "objective aspect angle alpha_opt, degrees",
                     WINGMAN_REF(model.bait.alpha_opt_rad), 0.0, 180.0, kDegToRad));
  f.push_back(Number("reward.bait.alpha0_deg", "angle constant alpha_0, degrees", WINGMAN_REF(model.bait.alpha0_rad),
                     0.1, 360.0, kDegToRad));
  f.push_back(Number("reward.bait.d_opt_m", "objective distance of r_d, m", WINGMAN_REF(model.bait.d_opt_m), 0.0, 1e6));
  f.push_back(Number("reward.bait.d0_m", "distance constant of r_d, m", WINGMAN_REF(model.bait.d0_m), 1.0, 1e6));
  f.push_back(Number("reward.bait.r_intercepted", "r_final for being intercepted",
                     WINGMAN_REF(model.bait.r_intercepted), -1000, 1000));
  f.push_back(Number("reward.bait.r_punish", "r_punish for collision or leaving the airspace",
                     WINGMAN_REF(model.bait.r_punish), -1000, 1000));
  f.push_back(Number("reward.bait.cone_penalty",
                     "subtracted while the bait is inside its target's interception zone (d < interception range, tail "
                     "towards it); 0: the paper",
                     WINGMAN_REF(model.bait.cone_penalty), 0.0, 1000));
  // [matrix_game]
  f.push_back(Number("matrix_game.w_angle", "payoff weight of r_p", WINGMAN_REF(model.matrix_game.w_angle), -100, 100));
  f.push_back(
      Number("matrix_game.w_distance", "payoff weight of r_d", WINGMAN_REF(model.matrix_game.w_distance), -100, 100));
  f.push_back(
      Number("matrix_game.w_velocity", "payoff weight of r_v", WINGMAN_REF(model.matrix_game.w_velocity), -100, 100));
  f.push_back(Number("matrix_game.d_opt_m", "objective distance of the payoff's r_d, m",
                     WINGMAN_REF(model.matrix_game.d_opt_m), 0.0, 1e6));
  f.push_back(Number("matrix_game.d0_m", "distance constant of the payoff's r_d, m",
                     WINGMAN_REF(model.matrix_game.d0_m), 1.0, 1e6));
  f.push_back(Number("matrix_game.interception_payoff", "payoff of a predicted interception (+ by blue, - of blue)",
                     WINGMAN_REF(model.matrix_game.interception_payoff), 0.0, 1000));
  f.push_back(Number("matrix_game.out_of_bounds_payoff", "payoff of blue's own predicted exit from the airspace",
                     WINGMAN_REF(model.matrix_game.out_of_bounds_payoff), -1000, 1000));
  f.push_back(Number("matrix_game.collision_payoff", "payoff of a predicted collision with the opponent",
                     WINGMAN_REF(model.matrix_game.collision_payoff), -1000, 1000));
  f.push_back(Number("matrix_game.collision_horizon_s",
                     "collisions are predicted this long past the period, flying straight, s",
                     WINGMAN_REF(model.matrix_game.collision_horizon_s), 0.0, 60.0));
  f.push_back(Number("matrix_game.recovery_load", "pull-out load (g) of the airspace look-ahead; 0 disables it",
                     WINGMAN_REF(model.matrix_game.recovery_load), 0.0, 20.0));
  f.push_back(Boolean("matrix_game.plain",
                      "true: the paper's plain one-step game, without collision prediction or recovery margin",
                      WINGMAN_BOOL(model.matrix_game.plain)));
  // [shield]
  f.push_back(Integer("shield.depth", "safety shield (+shield specs): 1 or 2 decision periods of worst-case look-ahead",
                      WINGMAN_INT(model.shield.depth), 1, 2));
  f.push_back(Boolean("shield.teammates", "safety shield: also avoid collisions with teammates that decided earlier",
                      WINGMAN_BOOL(model.shield.teammates)));
  f.push_back(Boolean("shield.matrix_game_when_unsafe",
                      "safety shield: when no action is safe, rank the least threatened ones by the matrix game's "
                      "scores instead of the policy's preference",
                      WINGMAN_BOOL(model.shield.matrix_game_when_unsafe)));
  f.push_back(Number("shield.margin_range_m",
                     "safety shield: ending the look-ahead within this range of an opponent that points at it "
                     "(margin_antenna_train_deg) is a threat; 0 disables, m",
                     WINGMAN_REF(model.shield.margin_range_m), 0.0, 100000.0));
  f.push_back(Number("shield.margin_antenna_train_deg", "safety shield: the margin zone's antenna train angle, degrees",
                     WINGMAN_REF(model.shield.margin_antenna_train_rad), 0.0, 180.0, kDegToRad));
  f.push_back(
      Number("shield.airspace_margin_m",
             "safety shield: an action from whose end the UAV cannot level off (pull-up at the climb load, push-over "
             "at the dive load) this far inside the floor and ceiling counts as leaving the airspace; 0 disables, m",
             WINGMAN_REF(model.shield.airspace_margin_m), 0.0, 5000.0));
  // [allocation]
  f.push_back(Integer("allocation.period_decisions",
                      "role and target allocation (model-flown teams, multi-UAV training) re-runs every this many "
                      "decisions and after every removal; the paper's 10",
                      WINGMAN_INT(model.allocation.period_decisions), 1, 100000));
  f.push_back(Number("allocation.extend_after_s",
                     "team-extend: a red leaves a slow fight with one blue only once it was slow at an allocation at "
                     "least this long ago, s",
                     WINGMAN_REF(model.allocation.extend_after_s), 0.0, 3600.0));
  f.push_back(Number("allocation.extend_speed_mps",
                     "team-extend: a red leaves a fight with one blue only while that blue and every red on it are "
                     "slower than this, m/s",
                     WINGMAN_REF(model.allocation.extend_speed_mps), 0.0, 10000.0));
  f.push_back(Number("allocation.extend_fight_range_m",
                     "team-extend: and every red on it is within this distance of it, m",
                     WINGMAN_REF(model.allocation.extend_fight_range_m), 0.0, 100000.0));
  f.push_back(Number("allocation.extend_leave_deg",
                     "team-extend: the red leaves only when the blue's nose is at least this far off it (antenna train "
                     "angle of the blue on it), degrees",
                     WINGMAN_REF(model.allocation.extend_leave_rad), 0.0, 180.0, kDegToRad));
  f.push_back(Number("allocation.extend_range_m",
                     "team-extend: the red that left the fight pursues again this far from the blue, m",
                     WINGMAN_REF(model.allocation.extend_range_m), 100.0, 100000.0));
  f.push_back(Number("allocation.extend_max_s", "team-extend: or after this long out of the fight, s",
                     WINGMAN_REF(model.allocation.extend_max_s), 1.0, 3600.0));
  // [scripted]
  f.push_back(Number("scripted.circle_radius_min_m", "circling target: smallest radius, m",
                     WINGMAN_REF(model.scripted.circle_radius_min_m), 100.0, 1e6));
  f.push_back(Number("scripted.circle_radius_max_m", "circling target: largest radius, m",
                     WINGMAN_REF(model.scripted.circle_radius_max_m), 100.0, 1e6));
  f.push_back(Number("scripted.random_hold_s", "random target: re-draws its manoeuvre this often, s",
                     WINGMAN_REF(model.scripted.random_hold_s), 0.01, 1e4));
  // [learner]
  f.push_back(Text("learner.algorithm", "dqn, double_dqn, double_dqn_per or meaddqn_per",
                   {[](const Settings& s) { return std::string(AlgorithmName(s.learner.algorithm)); },
                    [](Settings& s, const std::string& v) { s.learner.algorithm = ParseAlgorithm(v); }},
                   {"dqn", "double_dqn", "double_dqn_per", "meaddqn_per"}));
  f.push_back(Text("learner.hidden", "hidden layer widths of the Q-network, comma-separated",
                   {[](const Settings& s) { return FormatHidden(s.learner.hidden); },
                    [](Settings& s, const std::string& v) { s.learner.hidden = ParseHidden(v); }}));
  f.push_back(Text("learner.observation",
                   "what the trained network observes: paper (13 numbers), extended (33: also the most threatening "
                   "other opponent and the nearest teammate) or proximity (37: extended, and those two's distance at "
                   "close range and closing speed)",
                   {[](const Settings& s) { return std::string(sim::ObservationPresetName(s.learner.observation)); },
                    [](Settings& s, const std::string& v) { s.learner.observation = sim::ParseObservationPreset(v); }},
                   sim::ObservationPresetNames()));
  f.push_back(Number("learner.gamma", "discount factor", WINGMAN_REF(learner.gamma), 0.0, 1.0));
  f.push_back(Number("learner.learning_rate", "Adam learning rate", WINGMAN_REF(learner.learning_rate), 1e-8, 1.0));
  f.push_back(Integer("learner.batch_size", "minibatch size", WINGMAN_INT(learner.batch_size), 1, 1 << 20));
  f.push_back(Integer("learner.buffer_capacity", "replay buffer capacity, transitions",
                      WINGMAN_INT(learner.buffer_capacity), 1, 1e8));
  f.push_back(Number("learner.huber_delta", "Huber loss threshold", WINGMAN_REF(learner.huber_delta), 1e-6, 1e6));
  f.push_back(Number("learner.grad_clip_norm", "gradient-norm clip", WINGMAN_REF(learner.grad_clip_norm), 1e-6, 1e6));
  f.push_back(Number("learner.margin_loss_weight",
                     "experimental, measured harmful (docs/experiments/shield-teacher.md): "
                     "behind a teaching shield (schedule.shield): weight of DQfD's large-margin loss max(0, Q(s, "
                     "refused) + gap - Q(s, the shield's choice)) at states where the shield refused (or, watching, "
                     "would have refused) the proposal; 0 disables",
                     WINGMAN_REF(learner.margin_loss_weight), 0.0, 1000.0));
  f.push_back(Number("learner.margin_loss_gap", "experimental: the large-margin loss's gap, in Q-value units",
                     WINGMAN_REF(learner.margin_loss_gap), 0.0, 1000.0));
  f.push_back(Choice("learner.loss",
                     "td (the paper's DQN loss) or imitation (behind a teaching shield: cross-entropy toward the "
                     "shield's choice for the network's own ranking at every decision it decided or watched, no TD)",
                     WINGMAN_ENUM(Loss, learner.loss), {{Loss::kTd, "td"}, {Loss::kImitation, "imitation"}}));
  f.push_back(Integer("learner.target_sync_updates", "copy online to target every this many updates",
                      WINGMAN_INT(learner.target_sync_updates), 1, 1e9));
  f.push_back(Number("learner.per_alpha", "prioritized replay: priority exponent alpha", WINGMAN_REF(learner.per_alpha),
                     0.0, 1.0));
  f.push_back(Number("learner.per_beta_start",
                     "prioritized replay: importance exponent beta at the start (annealed to 1)",
                     WINGMAN_REF(learner.per_beta_start), 0.0, 1.0));
  f.push_back(Number("learner.per_epsilon", "prioritized replay: added to |TD error| before ^alpha",
                     WINGMAN_REF(learner.per_epsilon), 0.0, 1.0));
  f.push_back(
      Integer("learner.environments", "MEADDQN: parallel environments", WINGMAN_INT(learner.environments), 1, 256));
  f.push_back(Number("learner.epsilon_base", "MEADDQN: eps_i = base^(1 + exponent i/(N-1))",
                     WINGMAN_REF(learner.epsilon_base), 0.0, 1.0));
  f.push_back(Number("learner.epsilon_exponent", "MEADDQN: see epsilon_base", WINGMAN_REF(learner.epsilon_exponent),
                     0.0, 100.0));
  f.push_back(Number("learner.single_env_epsilon_start", "single-environment algorithms: epsilon at the start",
                     WINGMAN_REF(learner.single_env_epsilon_start), 0.0, 1.0));
  f.push_back(Number("learner.single_env_epsilon_end", "single-environment algorithms: epsilon after the decay",
                     WINGMAN_REF(learner.single_env_epsilon_end), 0.0, 1.0));
  f.push_back(Number("learner.single_env_epsilon_decay_fraction",
                     "single-environment algorithms: fraction of the stage the decay takes",
                     WINGMAN_REF(learner.single_env_epsilon_decay_fraction), 1e-6, 1.0));
  f.push_back(Number("learner.updates_per_env_step", "learner updates per environment step (enforced)",
                     WINGMAN_REF(learner.updates_per_env_step), 1e-6, 100.0));
  f.push_back(Integer("learner.learning_starts", "environment steps before the first update",
                      WINGMAN_INT(learner.learning_starts), 0, 1e9));
  f.push_back(Integer("learner.publish_every_updates", "the actors' network is refreshed this often, updates",
                      WINGMAN_INT(learner.publish_every_updates), 1, 1e9));
  f.push_back(
      Integer("learner.threads", "torch (and BLAS) threads of the learner", WINGMAN_INT(learner.threads), 1, 256));
  f.push_back(Choice(
      "learner.gemm",
      "the learner's matrix products: onednn (oneDNN's matmul, AVX-512 where the CPU has it) or blas (LibTorch's "
      "BLAS, OpenBLAS at the core $OPENBLAS_CORETYPE names); the same arithmetic to float rounding",
      WINGMAN_ENUM(Gemm, learner.gemm), {{Gemm::kOneDnn, "onednn"}, {Gemm::kBlas, "blas"}}));
  f.push_back(Choice("learner.precision",
                     "the learner's GEMM operands: fp32, or bf16 (rounded to bfloat16 for oneDNN's bf16 kernels, "
                     "fp32 accumulation; weights, Adam and the loss stay fp32; needs gemm = onednn)",
                     WINGMAN_ENUM(Precision, learner.precision),
                     {{Precision::kFp32, "fp32"}, {Precision::kBf16, "bf16"}}));
  f.push_back(Boolean("learner.deterministic",
                      "actor and learner in lockstep: bit-identical weights for one seed, thread count and kernels",
                      WINGMAN_BOOL(learner.deterministic)));
  f.push_back(Integer("learner.seed", "seed of the network initialisation, the environments and the sampling",
                      WINGMAN_INT(learner.seed), 0, 9.0e15));
  // [schedule]
  f.push_back(Integer("schedule.basic_straight_steps", "basic training vs the straight target, env steps",
                      WINGMAN_INT(schedule.basic_straight_steps), 1, 1e10));
  f.push_back(Integer("schedule.basic_circle_steps", "basic training vs the circling target, env steps",
                      WINGMAN_INT(schedule.basic_circle_steps), 1, 1e10));
  f.push_back(Integer("schedule.basic_random_steps", "basic training vs the random target, env steps",
                      WINGMAN_INT(schedule.basic_random_steps), 1, 1e10));
  f.push_back(Integer("schedule.basic_mixed_steps", "basic training vs all three mixed, env steps",
                      WINGMAN_INT(schedule.basic_mixed_steps), 1, 1e10));
  f.push_back(Integer("schedule.matrix_steps", "training vs the matrix-game blue, env steps",
                      WINGMAN_INT(schedule.matrix_steps), 1, 1e10));
  f.push_back(Text("schedule.self_play_models",
                   "self-play pool: comma-separated model files flown as blue in the matrix stage (self_play_share of "
                   "its episodes not scripted); empty: none",
                   {[](const Settings& s) { return JoinList(s.schedule.self_play_models); },
                    [](Settings& s, const std::string& v) { s.schedule.self_play_models = SplitList(v); }}));
  f.push_back(Number("schedule.self_play_share",
                     "self-play pool: share of the matrix stage's episodes not scripted that fly against a pool model",
                     WINGMAN_REF(schedule.self_play_share), 0.0, 1.0));
  f.push_back(Number("schedule.matrix_scripted_share",
                     "share of the matrix stage's episodes flown against a scripted target",
                     WINGMAN_REF(schedule.matrix_scripted_share), 0.0, 1.0));
  f.push_back(Integer("schedule.multi_steps", "multi-UAV training: env steps per turn",
                      WINGMAN_INT(schedule.multi_steps), 1, 1e10));
  f.push_back(Integer("schedule.multi_rounds", "multi-UAV training: rounds of a pursuit turn then a bait turn",
                      WINGMAN_INT(schedule.multi_rounds), 1, 1000));
  f.push_back(
      Text("schedule.multi_scenarios", "multi-UAV training: comma-separated NvM scenarios drawn per episode",
           {[](const Settings& s) { return sim::ScenarioListName(s.schedule.multi_scenarios); },
            [](Settings& s, const std::string& v) { s.schedule.multi_scenarios = sim::ParseScenarioList(v); }}));
  f.push_back(Text("schedule.multi_roles",
                   "multi-UAV training's roles: fixed (at the first allocation, targets re-allocated: the paper), "
                   "reallocated (by Table I as evaluation does) or none (every red UAV pursues its nearest live blue "
                   "as the `team` spec does; pursuit turns only, no --bait needed)",
                   {[](const Settings& s) { return std::string(MultiRolesName(s.schedule.multi_roles)); },
                    [](Settings& s, const std::string& v) { s.schedule.multi_roles = ParseMultiRoles(v); }},
                   {"fixed", "reallocated", "none"}));
  f.push_back(Boolean("schedule.multi_single_learner",
                      "multi-UAV training: true, only the trained role's lowest-id UAV learns in each episode and its "
                      "fellows fly the turn's starting model frozen (the paper's literal one agent in training status)",
                      WINGMAN_BOOL(schedule.multi_single_learner)));
  f.push_back(
      Boolean("schedule.shield",
              "training: true flies every red UAV behind the safety shield (shield.*) as a +shield spec does in "
              "evaluation, the transitions holding the action flown; false flies the networks' choice (the paper)",
              WINGMAN_BOOL(schedule.shield)));
  f.push_back(Number("schedule.episode_time_limit_s", "training episodes end in a standoff after this, s",
                     WINGMAN_REF(schedule.episode_time_limit_s), 1.0, sim::kMaxTimeLimitS));
  f.push_back(Integer("schedule.checkpoint_every_updates", "a checkpoint every this many updates",
                      WINGMAN_INT(schedule.checkpoint_every_updates), 1, 1e9));
  f.push_back(Integer("schedule.log_every_steps", "a progress line every this many env steps",
                      WINGMAN_INT(schedule.log_every_steps), 1, 1e10));
  f.push_back(Integer("schedule.snapshot_every_steps",
                      "save the model every this many env steps into snapshots/ (0: never)",
                      WINGMAN_INT(schedule.snapshot_every_steps), 0, 1e10));
  // [teacher]
  f.push_back(
      Boolean("teacher.lesson",
              "experimental, measured no better (docs/experiments/shield-teacher.md): training behind the shield: a "
              "refused proposal is also stored as a transition of its own, ending as the shield "
              "predicts (interception: r_intercepted, crash: r_punish, margin only: teacher.margin_refusal_reward)",
              WINGMAN_BOOL(schedule.teacher.lesson)));
  f.push_back(Choice("teacher.lesson_threats",
                     "experimental, with teacher.lesson: which refusals teach: all (every threat the shield predicts) "
                     "or crashes (collisions "
                     "and leaving the airspace only, predicted without a worst case over the opponents)",
                     WINGMAN_ENUM(LessonThreats, schedule.teacher.lesson_threats),
                     {{LessonThreats::kAll, "all"}, {LessonThreats::kCrashes, "crashes"}}));
  f.push_back(Number("teacher.margin_refusal_reward",
                     "experimental, with teacher.lesson: the reward of a proposal refused for a margin only (the "
                     "widened zone or the airspace's margin)",
                     WINGMAN_REF(schedule.teacher.margin_refusal_reward), -1000.0, 0.0));
  f.push_back(Boolean("teacher.shadow",
                      "training behind the shield, annealed: a learner flying an episode alone is still watched by the "
                      "shield, and where it would have refused the proposal the transition names the refusal and its "
                      "choice for the large-margin loss (DAgger)",
                      WINGMAN_BOOL(schedule.teacher.shadow)));
  f.push_back(Number("teacher.anneal_fraction",
                     "training behind the shield: > 0, each red flies an episode behind it with probability max(0, 1 - "
                     "t / (this x the stage's steps)), alone otherwise; 0, always behind it",
                     WINGMAN_REF(schedule.teacher.anneal_fraction), 0.0, 1.0));
  // [recipe]
  f.push_back(Integer("recipe.matrix_turns", "train --recipe: pursuit-matrix stages in a row, each from the last",
                      WINGMAN_INT(schedule.recipe.matrix_turns), 1, 100));
  f.push_back(Integer("recipe.imitation_steps",
                      "train --recipe: env steps of the pursuer's 1v1 imitation turn after both curricula (a "
                      "pursuit-matrix stage behind the shield, annealed, watched, learner.loss = imitation; 0: none)",
                      WINGMAN_INT(schedule.recipe.imitation_steps), 0, 1e10));
  f.push_back(Number("recipe.imitation_anneal_fraction",
                     "train --recipe: the imitation turn's shield leaves over this fraction of its steps",
                     WINGMAN_REF(schedule.recipe.imitation_anneal_fraction), 0.0, 1.0));
  f.push_back(Integer("recipe.teacher_steps",
                      "train --recipe: env steps of the teacher turn (multi-UAV pursuit without roles behind the "
                      "training shield, annealed away)",
                      WINGMAN_INT(schedule.recipe.teacher_steps), 1, 1e10));
  f.push_back(Number(
      "recipe.teacher_anneal_fraction",
      "train --recipe: the teacher turn's teacher.anneal_fraction (the shield leaves over this fraction of the turn)",
      WINGMAN_REF(schedule.recipe.teacher_anneal_fraction), 0.0, 1.0));
  f.push_back(Text(
      "recipe.teacher_observation",
      "train --recipe: the teacher turn's learner.observation (its start, trained on the paper's 13 numbers, is "
      "widened)",
      {[](const Settings& s) { return std::string(sim::ObservationPresetName(s.schedule.recipe.teacher_observation)); },
       [](Settings& s, const std::string& v) {
         s.schedule.recipe.teacher_observation = sim::ParseObservationPreset(v);
       }},
      sim::ObservationPresetNames()));
  f.push_back(Number("recipe.teacher_teammate_clearance_m",
                     "train --recipe: the teacher turn's reward.pursuit.teammate_clearance_m (0: no crowding cost), m",
                     WINGMAN_REF(schedule.recipe.teacher_teammate_clearance_m), 0.0, 1e5));
  f.push_back(Number("recipe.teacher_teammate_penalty",
                     "train --recipe: the teacher turn's reward.pursuit.teammate_penalty",
                     WINGMAN_REF(schedule.recipe.teacher_teammate_penalty), 0.0, 100));
  f.push_back(Number("recipe.teacher_teammate_horizon_s",
                     "train --recipe: the teacher turn's reward.pursuit.teammate_horizon_s, s",
                     WINGMAN_REF(schedule.recipe.teacher_teammate_horizon_s), 0.0, 60));
  f.push_back(Integer("recipe.candidate_every_steps",
                      "train --recipe: a candidate team every this many env steps of the teacher turn once the shield "
                      "has left (and its last model)",
                      WINGMAN_INT(schedule.recipe.candidate_every_steps), 1, 1e10));
  f.push_back(Integer("recipe.validation_seed",
                      "train --recipe: the first seed of the episodes the candidates are chosen on (flown pure against "
                      "the matrix game)",
                      WINGMAN_INT(schedule.recipe.validation_seed), 0, 1e15));
  f.push_back(Integer("recipe.validation_episodes", "train --recipe: episodes per scenario of the choice",
                      WINGMAN_INT(schedule.recipe.validation_episodes), 1, 1e6));
  f.push_back(Number("recipe.validation_time_limit_s",
                     "train --recipe: the choice's episodes end in a standoff after this, s",
                     WINGMAN_REF(schedule.recipe.validation_time_limit_s), 1.0, sim::kMaxTimeLimitS));
  return f;
}

#undef WINGMAN_BOOL
#undef WINGMAN_INT
#undef WINGMAN_REF

const Field* FindField(std::string_view key) {
  for (const Field& f : Fields())
    if (f.key == key) return &f;
  return nullptr;
}

std::string KnownKeysNear(std::string_view key) {
  // list the keys of the same section, or the sections when the section is wrong
  const std::string section(key.substr(0, key.rfind('.') == std::string_view::npos ? 0 : key.rfind('.')));
  std::string keys;
  for (const Field& f : Fields()) {
    const std::string f_section = f.key.substr(0, f.key.rfind('.'));
    if (f_section == section) keys += (keys.empty() ? "" : ", ") + f.key.substr(f.key.rfind('.') + 1);
  }
  if (!keys.empty()) return "expected one of [" + section + "] " + keys;
  std::string sections;
  std::string last;
  for (const Field& f : Fields()) {
    const std::string s = f.key.substr(0, f.key.rfind('.'));
    if (s != last) sections += (sections.empty() ? "" : ", ") + s;
    last = s;
  }
  return "expected a key in one of the sections " + sections;
}

[[noreturn]] void Fail(std::string_view origin, std::string_view key, const std::string& what) {
  throw ConfigError(std::string(origin) + ": key '" + std::string(key) + "' " + what);
}

std::string Describe(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

void SetNumber(Settings& s, const Field& f, double written, std::string_view origin) {
  if (!std::isfinite(written) || written < f.min || written > f.max) {
    Fail(origin, f.key,
         "= " + Describe(written) + " is out of range: expected " + Describe(f.min) +
             " <= value <= " + Describe(f.max) + " (" + f.doc + ")");
  }
  if (auto* ref = std::get_if<std::function<double&(Settings&)>>(&f.ref)) {
    (*ref)(s) = written * f.scale;
  } else if (auto* iref = std::get_if<std::function<std::int64_t&(Settings&)>>(&f.ref)) {
    if (written != std::floor(written)) Fail(origin, f.key, "= " + Describe(written) + ": expected an integer");
    (*iref)(s) = static_cast<std::int64_t>(written);
  }
}

bool IsNumberField(const Field& f) {
  return std::holds_alternative<std::function<double&(Settings&)>>(f.ref) ||
         std::holds_alternative<std::function<std::int64_t&(Settings&)>>(f.ref);
}

void SetString(Settings& s, const Field& f, const std::string& value, std::string_view origin) {
  if (!f.choices.empty()) {
    bool ok = false;
    std::string list;
    for (const std::string& c : f.choices) {
      ok = ok || c == value;
      list += (list.empty() ? "" : ", ") + c;
    }
    if (!ok) Fail(origin, f.key, "= '" + value + "': expected one of " + list);
  }
  try {
    std::get<Field::Text>(f.ref).set(s, value);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string(origin) + ": key '" + f.key + "': " + e.what());
  }
}

const char* ExpectedType(const Field& f) {
  if (std::holds_alternative<std::function<double&(Settings&)>>(f.ref)) return "a number";
  if (std::holds_alternative<std::function<std::int64_t&(Settings&)>>(f.ref)) return "an integer";
  if (std::holds_alternative<std::function<bool&(Settings&)>>(f.ref)) return "true or false";
  return "a string";
}

// Keys that settled studies removed, each with the value it had to hold for the
// behaviour that stayed: a stored settings dump (a checkpoint's, a recipe's step)
// names every key of its build, so such a key still reads at that value, and only
// there; at any other value it names what became of it.
struct RetiredKey {
  std::string_view key;
  double value;
  std::string_view why;
};
constexpr RetiredKey kRetiredKeys[] = {
    {"allocation.threat_range_m", 2000.0, "team-cover, team-drag and team-escort were removed"},
    {"allocation.threat_antenna_train_deg", 45.0, "team-cover, team-drag and team-escort were removed"},
    {"allocation.bracket_radius_m", 1500.0, "team-bracket was removed"},
    {"allocation.bracket_angle_deg", 120.0, "team-bracket was removed"},
};

// Boolean switches that became one value of a multi-valued key: a stored settings
// dump of an older build reads as the value they meant (false: the key's default).
struct RenamedSwitch {
  std::string_view key;
  std::string_view into;
  std::string_view value_when_true;
};
constexpr RenamedSwitch kRenamedSwitches[] = {
    {"schedule.multi_reallocate_roles", "schedule.multi_roles", "reallocated"},
    {"schedule.multi_no_roles", "schedule.multi_roles", "none"},
};

const RenamedSwitch* FindRenamed(std::string_view key) {
  for (const RenamedSwitch& r : kRenamedSwitches)
    if (r.key == key) return &r;
  return nullptr;
}

const RetiredKey* FindRetired(std::string_view key) {
  for (const RetiredKey& r : kRetiredKeys)
    if (r.key == key) return &r;
  return nullptr;
}

// Whether `key` is retired and `node` holds the value it had to; throws when it is
// retired and holds another.
bool RetiredAtItsValue(const toml::node& node, const std::string& key, std::string_view origin) {
  const RetiredKey* r = FindRetired(key);
  if (r == nullptr) return false;
  const std::optional<double> v = node.is_boolean() || node.is_string() ? std::nullopt : node.value<double>();
  if (v && *v == r->value) return true;
  Fail(origin, key,
       fmt::format("was removed ({}; docs/experiments/): it reads only at {}, the value this build flies", r->why,
                   Describe(r->value)));
}

// Whether `key` is a renamed switch; if so, applies what it meant (or throws when
// `node` is no boolean).
bool AppliedRenamedSwitch(Settings& s, const toml::node& node, const std::string& key, std::string_view origin) {
  const RenamedSwitch* r = FindRenamed(key);
  if (r == nullptr) return false;
  if (!node.is_boolean())
    Fail(
        origin, key,
        fmt::format("has the wrong type: expected true or false (it is now {} = \"{}\")", r->into, r->value_when_true));
  if (*node.value<bool>()) SetString(s, *FindField(r->into), std::string(r->value_when_true), origin);
  return true;
}

void ApplyNode(Settings& s, const toml::node& node, const std::string& key, std::string_view origin) {
  if (const toml::table* table = node.as_table()) {
    for (const auto& [k, child] : *table) {
      ApplyNode(s, child, key.empty() ? std::string(k.str()) : key + "." + std::string(k.str()), origin);
    }
    return;
  }
  const Field* f = FindField(key);
  if (f == nullptr && AppliedRenamedSwitch(s, node, key, origin)) return;
  if (f == nullptr && RetiredAtItsValue(node, key, origin)) return;
  if (f == nullptr) Fail(origin, key, "is unknown: " + KnownKeysNear(key));
  if (IsNumberField(*f)) {
    std::optional<double> v = node.value<double>();  // ints convert too
    if (!v || node.is_boolean() || node.is_string())
      Fail(origin, key, std::string("has the wrong type: expected ") + ExpectedType(*f));
    SetNumber(s, *f, *v, origin);
  } else if (std::holds_alternative<std::function<bool&(Settings&)>>(f->ref)) {
    if (!node.is_boolean()) Fail(origin, key, "has the wrong type: expected true or false");
    std::get<std::function<bool&(Settings&)>>(f->ref)(s) = *node.value<bool>();
  } else {
    if (!node.is_string()) Fail(origin, key, "has the wrong type: expected a string");
    SetString(s, *f, *node.value<std::string>(), origin);
  }
}

}  // namespace

const std::vector<Field>& Fields() {
  static const std::vector<Field> fields = BuildFields();
  return fields;
}

void ApplyToml(Settings& settings, std::string_view toml_text, std::string_view origin) {
  toml::table table;
  try {
    table = toml::parse(toml_text, origin);
  } catch (const toml::parse_error& e) {
    throw ConfigError(std::string(origin) + ":" + std::to_string(e.source().begin.line) +
                      ": not valid TOML: " + std::string(e.description()));
  }
  ApplyNode(settings, table, "", origin);
}

Settings LoadSettings(const std::filesystem::path& path) {
  // a FIFO or /dev/zero would block or fill memory: only regular files, and small ones
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw ConfigError(path.string() + ": no such config file (expected a TOML file, e.g. configs/default.toml)");
  if (!std::filesystem::is_regular_file(status))
    throw ConfigError(path.string() + ": not a regular file (expected a TOML file, e.g. configs/default.toml)");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxConfigBytes) {
    throw ConfigError(path.string() + ": " + std::to_string(size) +
                      " bytes is too large for a config file (expected at most " + std::to_string(kMaxConfigBytes) +
                      ")");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ConfigError(path.string() +
                      ": cannot open the config file (expected a TOML file, e.g. configs/default.toml)");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  text.resize(static_cast<std::size_t>(in.gcount()));
  Settings settings;
  ApplyToml(settings, text, path.string());
  Validate(settings, path.string());
  return settings;
}

void ApplyOverride(Settings& settings, std::string_view assignment) {
  const std::string origin = "--set " + std::string(assignment);
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw ConfigError(origin + ": expected section.key=value, e.g. --set flight.substep_s=0.05");
  const std::string key(assignment.substr(0, eq));
  const std::string value(assignment.substr(eq + 1));
  const Field* f = FindField(key);
  if (const RetiredKey* r = f == nullptr ? FindRetired(key) : nullptr)
    Fail(origin, key, fmt::format("was removed ({}; docs/experiments/)", r->why));
  if (const RenamedSwitch* r = f == nullptr ? FindRenamed(key) : nullptr)
    Fail(origin, key, fmt::format("was replaced by {} (true is --set {}={})", r->into, r->into, r->value_when_true));
  if (f == nullptr) Fail(origin, key, "is unknown: " + KnownKeysNear(key));
  if (IsNumberField(*f)) {
    const bool integer = std::holds_alternative<std::function<std::int64_t&(Settings&)>>(f->ref);
    std::optional<double> v;
    if (integer) {
      if (const auto i = ParseDecimalInteger(value)) v = static_cast<double>(*i);
    } else {
      v = ParseDecimalNumber(value);
    }
    if (!v) {
      Fail(origin, key,
           std::string("= '") + value + "': expected " + ExpectedType(*f) +
               (integer ? " in base 10" : " in decimal notation (e.g. 0.05 or 5e-2)"));
    }
    SetNumber(settings, *f, *v, origin);
  } else if (std::holds_alternative<std::function<bool&(Settings&)>>(f->ref)) {
    if (value != "true" && value != "false") Fail(origin, key, "= '" + value + "': expected true or false");
    std::get<std::function<bool&(Settings&)>>(f->ref)(settings) = value == "true";
  } else {
    SetString(settings, *f, value, origin);
  }
  Validate(settings, origin);
}

void Validate(const Settings& s, std::string_view origin) {
  const sim::Model& m = s.model;
  auto require = [&](bool ok, std::string_view keys, std::string_view what) {
    if (!ok) throw ConfigError(std::string(origin) + ": keys " + std::string(keys) + ": expected " + std::string(what));
  };
  require(m.flight.speed_min_mps < m.flight.speed_max_mps, "flight.speed_min_mps, flight.speed_max_mps",
          "speed_min_mps < speed_max_mps");
  require(m.flight.substep_s <= m.flight.decision_period_s, "flight.substep_s, flight.decision_period_s",
          "substep_s <= decision_period_s");
  require(m.airspace.altitude_min_m < m.airspace.altitude_max_m, "airspace.altitude_min_m, airspace.altitude_max_m",
          "altitude_min_m < altitude_max_m");
  require(m.init.speed_mps >= m.flight.speed_min_mps && m.init.speed_mps <= m.flight.speed_max_mps,
          "init.speed_mps, flight.speed_min_mps, flight.speed_max_mps", "the initial speed within the speed limits");
  require(m.init.red_altitude_m - 0.5 * m.init.box_z_m > m.airspace.altitude_min_m &&
              m.init.red_altitude_m + 0.5 * m.init.box_z_m < m.airspace.altitude_max_m,
          "init.red_altitude_m, init.box_z_m, airspace.*", "the spawn box inside the airspace");
  require(m.init.vacuum_x_m < m.init.box_x_m || m.init.vacuum_y_m < m.init.box_y_m, "init.vacuum_x_m, init.vacuum_y_m",
          "a vacuum zone smaller than the spawn box");
  require(s.learner.single_env_epsilon_end <= s.learner.single_env_epsilon_start,
          "learner.single_env_epsilon_start, learner.single_env_epsilon_end", "the epsilon decay not to increase");
  require(s.learner.precision == config::Precision::kFp32 || s.learner.gemm == config::Gemm::kOneDnn,
          "learner.precision, learner.gemm", "gemm = \"onednn\" for precision = \"bf16\" (BLAS has no bf16 GEMM here)");
  require(m.scripted.circle_radius_min_m <= m.scripted.circle_radius_max_m,
          "scripted.circle_radius_min_m, scripted.circle_radius_max_m", "circle_radius_min_m <= circle_radius_max_m");
}

std::string ToToml(const Settings& settings) {
  Settings copy = settings;
  std::string out =
      "# Wingman settings: every key with its unit. Files name only what they change;\n"
      "# `wingman config --config FILE --set key=value` prints the effective result.\n";
  std::string section;
  for (const Field& f : Fields()) {
    const std::string s = f.key.substr(0, f.key.rfind('.'));
    const std::string name = f.key.substr(f.key.rfind('.') + 1);
    if (s != section) {
      out += "\n[" + s + "]\n";
      section = s;
    }
    std::string value;
    if (auto* ref = std::get_if<std::function<double&(Settings&)>>(&f.ref)) {
      value = fmt::format("{:.12g}", (*ref)(copy) / f.scale);
      if (value.find_first_of(".eEn") == std::string::npos) value += ".0";
    } else if (auto* iref = std::get_if<std::function<std::int64_t&(Settings&)>>(&f.ref)) {
      value = std::to_string((*iref)(copy));
    } else if (auto* bref = std::get_if<std::function<bool&(Settings&)>>(&f.ref)) {
      value = (*bref)(copy) ? "true" : "false";
    } else {
      value = fmt::format("\"{}\"", std::get<Field::Text>(f.ref).get(copy));
    }
    out += name + " = " + value + "  # " + f.doc + "\n";
  }
  return out;
}

}  // namespace wingman::config
