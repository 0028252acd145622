// Settings of the red learner and of its training schedule, typed once at load
// (the algorithm as an enum, the hidden widths as numbers, the scenarios as
// scenarios). No LibTorch: the learner (src/rl) reads them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/observation.h"
#include "sim/scenario.h"

namespace wingman::config {

/// DQN family member: the comparison of paper Fig. 9 runs all four.
enum class Algorithm { kDqn, kDoubleDqn, kDoubleDqnPer, kMeaddqnPer };

const char* AlgorithmName(Algorithm a);
/// "dqn", "double_dqn", "double_dqn_per", "meaddqn_per"; throws std::invalid_argument.
Algorithm ParseAlgorithm(const std::string& name);
inline bool UsesDoubleQ(Algorithm a) { return a != Algorithm::kDqn; }
inline bool UsesPer(Algorithm a) { return a == Algorithm::kDoubleDqnPer || a == Algorithm::kMeaddqnPer; }
inline bool UsesManyEnvs(Algorithm a) { return a == Algorithm::kMeaddqnPer; }

/// Parses hidden layer widths "512,1024,512"; throws std::invalid_argument.
std::vector<std::int64_t> ParseHidden(const std::string& text);
/// The widths as the config writes them: "512,1024,512".
std::string FormatHidden(const std::vector<std::int64_t>& widths);

/// What the learner minimises: the TD loss (DQN's, the paper's), or, behind a
/// teaching shield, imitation of the shield: the cross-entropy between the
/// network's outputs, read as logits, and the action the shield chose for the
/// network's own ranking, at every decision it decided or watched (DAgger with
/// the shielded network as the expert; no TD loss, the outputs cease to be values).
enum class Loss { kTd, kImitation };

/// Where the learner's GEMMs run: oneDNN's matmul (its AVX-512 kernels where the CPU
/// has them) or LibTorch's BLAS (OpenBLAS, at the core $OPENBLAS_CORETYPE sets).
enum class Gemm { kOneDnn, kBlas };

/// The learner's GEMM operands: fp32, or rounded to bfloat16 for oneDNN's bf16
/// kernels (fp32 accumulation; the weights, Adam's state and the loss stay fp32).
enum class Precision { kFp32, kBf16 };

struct LearnerConfig {
  Algorithm algorithm = Algorithm::kMeaddqnPer;
  std::vector<std::int64_t> hidden = {512, 1024, 512};                  // hidden layer widths of the Q-network MLP
  sim::ObservationPreset observation = sim::ObservationPreset::kPaper;  // the network's inputs
  double gamma = 0.95;
  double learning_rate = 1e-4;
  std::int64_t batch_size = 1024;
  std::int64_t buffer_capacity = 100000;
  double huber_delta = 1.0;
  double grad_clip_norm = 10.0;
  // DQfD's large margin (Hester et al. 2018) behind a teaching shield: at states
  // where the shield refused the proposal, weight x max(0, Q(s, refused) + gap -
  // Q(s, the shield's choice)) joins the loss (0: off)
  double margin_loss_weight = 0.0;
  double margin_loss_gap = 1.0;
  Loss loss = Loss::kTd;
  std::int64_t target_sync_updates = 500;  // copy online -> target every this many updates
  // prioritized replay
  double per_alpha = 0.6;
  double per_beta_start = 0.4;  // annealed linearly to 1 over the stage
  double per_epsilon = 1e-6;
  // collection
  std::int64_t environments = 8;  // MEADDQN's parallel environments (1 for the others)
  double epsilon_base = 0.4;      // Ape-X: eps_i = base^(1 + exponent i / (N - 1))
  double epsilon_exponent = 7.0;
  double single_env_epsilon_start = 1.0;  // single-environment algorithms: linear decay
  double single_env_epsilon_end = 0.05;
  double single_env_epsilon_decay_fraction = 0.3;  // of the stage's steps
  double updates_per_env_step = 1.0 / 64.0;        // enforced ratio of learner updates to env steps
  std::int64_t learning_starts = 5000;             // env steps before the first update
  std::int64_t publish_every_updates = 20;         // actors' network refreshed this often
  std::int64_t threads = 1;                        // torch threads of the learner
  Gemm gemm = Gemm::kOneDnn;                       // the learner's GEMMs (the actor's pass is its own)
  Precision precision = Precision::kFp32;          // their operands (bf16 needs gemm = onednn)
  // actor and learner in lockstep: the actor steps only while no update is owed,
  // so every update samples the same replay and every actor step flies the same
  // weights in every run (bit-identical training for one seed, BLAS thread count
  // and kernel path; slower, since the two no longer overlap)
  bool deterministic = false;
  std::int64_t seed = 1;
};

/// Which refusals teach a lesson (teacher.lesson): every kind the shield predicts,
/// or only crashes (a collision, leaving the airspace), whose prediction needs no
/// worst case over the opponents' next actions.
enum class LessonThreats { kAll, kCrashes };

/// The shield as a teacher in training behind it (schedule.shield; beyond the
/// paper, docs/experiments/shield-teacher.md): what a refused proposal teaches, and how the shield
/// leaves so that the network ends the turn flying alone.
struct TeacherConfig {
  // where the shield refuses a learner's proposal, the proposal is also stored as
  // a transition of its own that ends as the shield predicts (Alshiekh et al.
  // 2018, the punishment variant): an interception with the role's r_intercepted,
  // a crash (collision, leaving the airspace) with its r_punish, a refusal for a
  // margin only (the widened zone, the airspace's margin) with margin_refusal_reward
  bool lesson = false;
  LessonThreats lesson_threats = LessonThreats::kAll;
  double margin_refusal_reward = -5.0;
  // > 0: each red flies an episode behind the shield with probability
  // max(0, 1 - t / (anneal_fraction x the stage's steps)), drawn per episode; the
  // rest of the stage it flies alone (0: always behind it)
  double anneal_fraction = 0.0;
  // DAgger (Ross et al. 2011): a learner flying an episode alone (annealing) is
  // still watched by the shield; where it would have refused the proposal, the
  // transition (of the proposal, flown) names the refusal and the shield's choice
  // for the large-margin loss
  bool shadow = false;
  // not a settings key: set from learner.loss = imitation, which needs the label
  // of every decision (the shield's choice for the network's own ranking, not for
  // an exploring proposal)
  bool label_every_decision = false;
};

/// `train --recipe team` (beyond the paper, docs/recipe.md): what the recipe adds to
/// the schedule's stages to go from random weights to the shipped team.
struct RecipeConfig {
  // pursuit-matrix stages in a row (the second from the first): the matrix stage's
  // budget twice is what the pursuer needs against the matrix game
  std::int64_t matrix_turns = 2;
  // the 1v1 pursuer's imitation turn, from the duel's last pursuer (0: none): one
  // more pursuit-matrix stage behind the training shield, annealed away over this
  // fraction of it, the learner watched after and learning the shield's choices
  // (learner.loss = imitation); its model is the recipe's `pursuit`
  std::int64_t imitation_steps = 400000;
  double imitation_anneal_fraction = 0.125;
  // the teacher turn: multi-UAV pursuit without roles behind the training shield,
  // annealed away over this fraction of its steps
  std::int64_t teacher_steps = 300000;
  double teacher_anneal_fraction = 0.5;
  // the teacher turn's inputs (its start, trained on the paper's, is widened) and
  // its crowding cost (reward.pursuit.teammate_*): the two that keep the pure team's
  // reds from colliding (docs/experiments/shield-teacher.md, the tenth turn)
  sim::ObservationPreset teacher_observation = sim::ObservationPreset::kProximity;
  double teacher_teammate_clearance_m = 300.0;
  double teacher_teammate_penalty = 3.0;
  double teacher_teammate_horizon_s = 3.0;
  // the teacher turn's snapshots weighed in the choice, every this many env steps
  // once the shield has left (and its last model)
  std::int64_t candidate_every_steps = 50000;
  // the choice between candidates: each flown pure (team) against the
  // matrix game on these seeds, in schedule.multi_scenarios at this time limit
  std::int64_t validation_seed = 5201;
  std::int64_t validation_episodes = 100;
  double validation_time_limit_s = 300.0;
};

/// The roles in multi-UAV training: fixed at the first allocation, targets
/// re-allocated (the paper's training); re-allocated by Table I as evaluation
/// does; or none: every red pursues its nearest live blue as the `team` spec
/// flies, and the schedule has pursuit turns only (beyond the paper: the
/// ablation of its roles in training).
enum class MultiRoles { kFixed, kReallocated, kNone };

const char* MultiRolesName(MultiRoles roles);
/// "fixed", "reallocated", "none"; throws std::invalid_argument.
MultiRoles ParseMultiRoles(const std::string& name);

/// Step budgets of the paper's schedule (paper V): env steps per stage.
struct ScheduleConfig {
  std::int64_t basic_straight_steps = 200000;
  std::int64_t basic_circle_steps = 200000;
  std::int64_t basic_random_steps = 200000;
  std::int64_t basic_mixed_steps = 600000;
  std::int64_t matrix_steps = 400000;
  // Share of the matrix stage's episodes flown against a scripted target (drawn
  // like the mixed stage): against the matrix game alone the policy forgets how
  // to catch them (docs/MODEL.md).
  double matrix_scripted_share = 0.25;
  // The self-play pool (beyond the paper): of the matrix stage's episodes not
  // flown against a scripted target, this share is flown against one of these
  // trained red models flying blue, drawn uniformly
  std::vector<std::string> self_play_models;
  double self_play_share = 0.0;
  // multi-UAV training (paper V-C): turns of one role learning while the other is frozen
  std::int64_t multi_steps = 200000;  // env steps per turn
  std::int64_t multi_rounds = 1;      // each round: a pursuit turn, then a bait turn
  // drawn per episode (bait turns skip those with no bait)
  std::vector<sim::Scenario> multi_scenarios = {{2, 1}, {2, 2}, {3, 2}};
  MultiRoles multi_roles = MultiRoles::kFixed;
  // true: the paper's literal "only one agent in training status": in each episode
  // only the trained role's lowest-id UAV learns; its fellows of that role fly the
  // turn's starting network frozen
  bool multi_single_learner = false;
  // true: in training every red UAV flies behind the safety shield (shield.*), as
  // a `+shield` spec flies in evaluation; transitions hold the action flown
  // (beyond the paper: a policy trained for the actions its shield leaves)
  bool shield = false;
  TeacherConfig teacher;  // with shield: the shield as a teacher
  RecipeConfig recipe;    // train --recipe
  double episode_time_limit_s = 300.0;
  std::int64_t checkpoint_every_updates = 2000;
  std::int64_t log_every_steps = 20000;
  // a model saved every this many env steps for learning curves (0: none)
  std::int64_t snapshot_every_steps = 0;
};

}  // namespace wingman::config
