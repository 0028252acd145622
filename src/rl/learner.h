// The DQN-family learner (Double DQN target, Huber loss weighted by importance
// weights, Adam, gradient-norm clipping) and its checkpoints. The update is
// learner.cc, the checkpoints and the start from a model learner_checkpoint.cc,
// the optimizer's step rl/adam_step.h, model files rl/model_io.h.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "config/learner.h"
#include "dist/communicator.h"
#include "rl/mlp_pass.h"
#include "rl/model_file.h"
#include "rl/q_network.h"
#include "rl/replay.h"

namespace wingman::rl {

/// A non-finite loss, TD error or gradient: training stops, the last checkpoint stays.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct UpdateResult {
  double loss = 0.0;
};

class Learner {
 public:
  explicit Learner(const config::LearnerConfig& config);

  /// Data-parallel learning over the ranks of `comm`: each rank's batch is its
  /// share of learner.batch_size, and every update applies the gradient of the
  /// whole batch (the ranks' gradients summed with an allreduce), so the ranks'
  /// weights stay identical. Every rank must then update in step. Default: one process.
  void set_communicator(dist::Communicator& comm) { comm_ = &comm; }

  /// One gradient step on `batch`; writes each sample's TD error (y - Q(s, a)).
  UpdateResult Update(const Batch& batch, std::vector<float>& td_errors);
  /// The gradient of the loss on `batch` (the whole job's batch under a
  /// communicator), flattened parameter by parameter, before clipping; the weights
  /// are left as they are.
  std::vector<float> Gradient(const Batch& batch);
  /// The bootstrap targets y = r + gamma (1 - terminal) Q'(s', a*): a* from the
  /// online network (Double DQN) or the target network's max (DQN).
  torch::Tensor Targets(const torch::Tensor& rewards, const torch::Tensor& next_obs, const torch::Tensor& terminals);
  void SyncTarget();

  QNetwork& online() { return online_; }
  QNetwork& target() { return target_; }
  std::int64_t updates() const { return updates_; }
  void set_updates(std::int64_t n) { updates_ = n; }
  config::Algorithm algorithm() const { return algorithm_; }

  /// Writes online, target and optimizer into `dir` (created), atomically per file.
  void SaveCheckpoint(const std::filesystem::path& dir) const;
  /// Reads them back; throws ModelError naming the file on any mismatch.
  void LoadCheckpoint(const std::filesystem::path& dir);
  /// Starts from the weights of a model file (online and target). A paper-preset
  /// model starts an extended learner through WidenInputs (it flies as before
  /// until it learns to use the added inputs); any other mismatch throws ModelError.
  void InitFromModel(const std::filesystem::path& model_file);

 private:
  config::LearnerConfig config_;
  config::Algorithm algorithm_;
  QNetwork online_;
  QNetwork target_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  MlpPass pass_;  // the update's forward and backward passes, buffers kept
  std::int64_t updates_ = 0;
  dist::Communicator* comm_ = &dist::Local();
  std::vector<float> gradient_;  // the flattened gradient and the loss, reduced across ranks

  /// The loss on `batch` (of the whole job's batch) and its gradient (reduced
  /// across the ranks), TD errors into `td_errors`; throws NumericalError on a
  /// non-finite loss or TD error.
  double Backward(const Batch& batch, std::vector<float>& td_errors);
  /// Per sample: learner.margin_loss_weight x max(0, Q(s, refused) + gap - Q(s, preferred))
  /// where the shield refused (or would have refused) a proposal, 0 elsewhere.
  torch::Tensor MarginLoss(const torch::Tensor& q_all, const Batch& batch) const;
  /// Per sample (learner.loss = imitation): the cross-entropy between the outputs
  /// as logits and the shield's choice, where the sample has one (0 elsewhere).
  torch::Tensor ImitationLoss(const torch::Tensor& q_all, const Batch& batch) const;
  /// Sums the ranks' gradients, and their shares of the loss (returned).
  double ReduceGradients(double loss);
};

}  // namespace wingman::rl
