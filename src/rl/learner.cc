#include "rl/learner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "rl/adam_step.h"
#include "rl/onednn_matmul.h"
#include "sim/actions.h"
#include "sim/observation.h"

namespace wingman::rl {

namespace fs = std::filesystem;

namespace {

// The initial weights come from the config's seed, so a run is repeatable.
QNetwork SeededNetwork(const config::LearnerConfig& config) {
  torch::manual_seed(config.seed);
  return QNetwork(sim::ObservationSize(config.observation), config.hidden, sim::kActionCount);
}

}  // namespace

Learner::Learner(const config::LearnerConfig& config)
    : config_(config),
      algorithm_(config.algorithm),
      online_(SeededNetwork(config)),
      target_(SeededNetwork(config)),
      pass_(config.gemm, config.precision) {
  if (config.precision == config::Precision::kBf16 && OneDnnMatmulKernel(/*bf16=*/true) == "unavailable")
    throw std::invalid_argument(
        "learner.precision = bf16: oneDNN has no bf16 matmul on this CPU (expected one with AVX-512), or set "
        "learner.precision = \"fp32\"");
  optimizer_ =
      std::make_unique<torch::optim::Adam>(online_->parameters(), torch::optim::AdamOptions(config.learning_rate));
}

void Learner::SyncTarget() { CopyParameters(online_, target_); }

torch::Tensor Learner::Targets(const torch::Tensor& rewards, const torch::Tensor& next_obs,
                               const torch::Tensor& terminals) {
  torch::NoGradGuard no_grad;
  const torch::Tensor& next_target = pass_.Evaluate(*target_, next_obs, 0);
  torch::Tensor bootstrap;
  if (config::UsesDoubleQ(algorithm_)) {
    const torch::Tensor best = pass_.Evaluate(*online_, next_obs, 1).argmax(1, /*keepdim=*/true);
    bootstrap = next_target.gather(1, best).squeeze(1);
  } else {
    bootstrap = std::get<0>(next_target.max(1));
  }
  return rewards + static_cast<float>(config_.gamma) * (1.0f - terminals) * bootstrap;
}

torch::Tensor Learner::MarginLoss(const torch::Tensor& q_all, const Batch& batch) const {
  const auto n = static_cast<std::int64_t>(batch.size());
  const auto i64 = torch::TensorOptions().dtype(torch::kInt64);
  const torch::Tensor refused = torch::from_blob(const_cast<std::int64_t*>(batch.refused.data()), {n, 1}, i64);
  const torch::Tensor preferred = torch::from_blob(const_cast<std::int64_t*>(batch.preferred.data()), {n, 1}, i64);
  const torch::Tensor taught = refused.squeeze(1) >= 0;
  // rows with none gather action 0 and are masked out
  const torch::Tensor q_refused = q_all.gather(1, refused.clamp_min(0)).squeeze(1);
  const torch::Tensor q_preferred = q_all.gather(1, preferred.clamp_min(0)).squeeze(1);
  const torch::Tensor hinge = torch::relu(q_refused + config_.margin_loss_gap - q_preferred);
  return config_.margin_loss_weight * hinge * taught.to(torch::kFloat32);
}

torch::Tensor Learner::ImitationLoss(const torch::Tensor& q_all, const Batch& batch) const {
  const auto n = static_cast<std::int64_t>(batch.size());
  const torch::Tensor label = torch::from_blob(const_cast<std::int64_t*>(batch.preferred.data()), {n},
                                               torch::TensorOptions().dtype(torch::kInt64));
  const torch::Tensor labelled = label >= 0;
  namespace F = torch::nn::functional;
  const torch::Tensor cross_entropy = F::cross_entropy(
      q_all, label.clamp_min(0), F::CrossEntropyFuncOptions().reduction(torch::kNone));  // rows without: masked
  return cross_entropy * labelled.to(torch::kFloat32);
}

double Learner::Backward(const Batch& batch, std::vector<float>& td_errors) {
  const auto n = static_cast<std::int64_t>(batch.size());
  const std::int64_t kObs = online_->inputs();
  // the batch outlives the update, so the tensors can borrow its memory
  auto f32 = torch::TensorOptions().dtype(torch::kFloat32);
  const torch::Tensor obs = torch::from_blob(const_cast<float*>(batch.obs.data()), {n, kObs}, f32);
  const torch::Tensor next_obs = torch::from_blob(const_cast<float*>(batch.next_obs.data()), {n, kObs}, f32);
  const torch::Tensor rewards = torch::from_blob(const_cast<float*>(batch.rewards.data()), {n}, f32);
  const torch::Tensor terminals = torch::from_blob(const_cast<float*>(batch.terminals.data()), {n}, f32);
  const torch::Tensor weights = torch::from_blob(const_cast<float*>(batch.weights.data()), {n}, f32);
  const torch::Tensor actions = torch::from_blob(const_cast<std::int64_t*>(batch.actions.data()), {n, 1},
                                                 torch::TensorOptions().dtype(torch::kInt64));

  // autograd only from the loss back to the Q-values; MlpPass takes it through the network
  const torch::Tensor q_all = pass_.Forward(*online_, obs).detach().requires_grad_(true);
  torch::Tensor sample_loss, td;
  if (config_.loss == config::Loss::kImitation) {
    // no bootstrap: the replay's priorities follow each sample's cross-entropy
    if (batch.preferred.size() != batch.size())
      throw std::invalid_argument("Learner: learner.loss = imitation needs every sample's label");
    const torch::Tensor per_sample = ImitationLoss(q_all, batch);
    sample_loss = weights * per_sample;
    td = per_sample.detach().contiguous();
  } else {
    const torch::Tensor y = Targets(rewards, next_obs, terminals);
    const torch::Tensor q = q_all.gather(1, actions).squeeze(1);
    namespace F = torch::nn::functional;
    const torch::Tensor per_sample =
        F::huber_loss(q, y, F::HuberLossFuncOptions().reduction(torch::kNone).delta(config_.huber_delta));
    sample_loss = weights * per_sample;
    if (config_.margin_loss_weight > 0.0 && batch.refused.size() == batch.size() &&
        batch.preferred.size() == batch.size())
      sample_loss = sample_loss + MarginLoss(q_all, batch);
    td = (y - q.detach()).contiguous();
  }
  // the mean over the whole batch: over this rank's share of it, each share's sum
  // over the whole batch's size, so that the ranks' gradients add up to its mean
  const torch::Tensor loss =
      comm_->size() == 1 ? sample_loss.mean() : sample_loss.sum() / static_cast<double>(config_.batch_size);
  // a non-finite number stops training before it reaches the weights or the
  // replay priorities (a NaN priority would collapse sampling onto one slot)
  const double loss_value = loss.item<double>();
  if (!std::isfinite(loss_value) || !torch::isfinite(td).all().item<bool>()) {
    throw NumericalError(
        fmt::format("update {}: the loss is {} and {} of {} TD errors are not finite (the weights are "
                    "left as they were)",
                    updates_ + 1, loss_value, (~torch::isfinite(td)).sum().item<std::int64_t>(), n));
  }
  loss.backward();
  pass_.Backward(*online_, q_all.grad());
  td_errors.assign(td.data_ptr<float>(), td.data_ptr<float>() + n);
  return ReduceGradients(loss_value);
}

namespace {

// The parameters' gradients one after another into `flat` (resized to hold
// them and `extra` more), and back.
void FlattenGradients(const QNetwork& net, std::vector<float>& flat, std::size_t extra) {
  std::size_t total = 0;
  for (const auto& p : net->parameters()) total += static_cast<std::size_t>(p.numel());
  flat.resize(total + extra);
  std::size_t at = 0;
  for (const auto& p : net->parameters()) {
    const torch::Tensor g = p.grad().contiguous();
    std::copy(g.data_ptr<float>(), g.data_ptr<float>() + g.numel(), flat.begin() + static_cast<std::ptrdiff_t>(at));
    at += static_cast<std::size_t>(g.numel());
  }
}

void UnflattenGradients(QNetwork& net, std::vector<float>& flat) {
  torch::NoGradGuard no_grad;
  std::size_t at = 0;
  for (auto& p : net->parameters()) {
    p.mutable_grad().copy_(torch::from_blob(flat.data() + at, p.sizes(), torch::kFloat32));
    at += static_cast<std::size_t>(p.numel());
  }
}

}  // namespace

double Learner::ReduceGradients(double loss) {
  if (comm_->size() == 1) return loss;
  FlattenGradients(online_, gradient_, 1);
  gradient_.back() = static_cast<float>(loss);  // this rank's share of the whole batch's loss
  comm_->AllreduceSum(gradient_);
  UnflattenGradients(online_, gradient_);
  return gradient_.back();
}

UpdateResult Learner::Update(const Batch& batch, std::vector<float>& td_errors) {
  const double loss_value = Backward(batch, td_errors);
  const double grad_norm = GradientNorm(online_);
  if (!std::isfinite(grad_norm))
    throw NumericalError(
        fmt::format("update {}: the gradient norm is {} (the weights are left as they were)", updates_ + 1, grad_norm));
  // clip_grad_norm_'s rule (scale by max / (norm + 1e-6) when that is below 1),
  // applied inside Adam's pass instead of a pass of its own
  const double clip = config_.grad_clip_norm / (grad_norm + 1e-6);
  FusedAdamStep(*optimizer_, clip < 1.0 ? static_cast<float>(clip) : 1.0f);
  ++updates_;
  return {loss_value};
}

std::vector<float> Learner::Gradient(const Batch& batch) {
  std::vector<float> td, flat;
  Backward(batch, td);
  FlattenGradients(online_, flat, 0);
  optimizer_->zero_grad();
  return flat;
}

}  // namespace wingman::rl
