#include "rl/learner.h"

#include <algorithm>
#include <cmath>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <ATen/Parallel.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/atomic_file.h"
#include "rl/model_archive.h"
#include "rl/model_inspect.h"
#include "rl/weights_file.h"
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
      pass_(config.gemm) {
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

namespace {

// m = b1 m + (1 - b1) g; v = b2 v + (1 - b2) g^2; p -= step (m / (sqrt(v) / sqrt_bc2 + eps))
// (g scaled by grad_scale first: gradient clipping folded into the same pass)
struct AdamScalars {
  float b1, one_minus_b1, b2, one_minus_b2, sqrt_bc2, eps, step, grad_scale;
};

void AdamRangePortable(const AdamScalars& s, float* p, const float* g, float* m, float* v, std::int64_t n) {
  for (std::int64_t i = 0; i < n; ++i) {
    const float gi = g[i] * s.grad_scale;
    m[i] = m[i] * s.b1 + gi * s.one_minus_b1;
    v[i] = v[i] * s.b2 + s.one_minus_b2 * gi * gi;
    p[i] -= s.step * (m[i] / (std::sqrt(v[i]) / s.sqrt_bc2 + s.eps));
  }
}

#if defined(__x86_64__)
__attribute__((target("avx2,fma"))) void AdamRangeAvx2(const AdamScalars& s, float* p, const float* g, float* m,
                                                       float* v, std::int64_t n) {
  const __m256 b1 = _mm256_set1_ps(s.b1), c1 = _mm256_set1_ps(s.one_minus_b1), b2 = _mm256_set1_ps(s.b2),
               c2 = _mm256_set1_ps(s.one_minus_b2), bc = _mm256_set1_ps(s.sqrt_bc2), eps = _mm256_set1_ps(s.eps),
               step = _mm256_set1_ps(s.step), scale = _mm256_set1_ps(s.grad_scale);
  std::int64_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256 gi = _mm256_mul_ps(_mm256_loadu_ps(g + i), scale);
    const __m256 mi = _mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(m + i), b1), _mm256_mul_ps(gi, c1));
    const __m256 vi =
        _mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(v + i), b2), _mm256_mul_ps(_mm256_mul_ps(c2, gi), gi));
    const __m256 denom = _mm256_add_ps(_mm256_div_ps(_mm256_sqrt_ps(vi), bc), eps);
    _mm256_storeu_ps(m + i, mi);
    _mm256_storeu_ps(v + i, vi);
    _mm256_storeu_ps(p + i, _mm256_sub_ps(_mm256_loadu_ps(p + i), _mm256_mul_ps(step, _mm256_div_ps(mi, denom))));
  }
  AdamRangePortable(s, p + i, g + i, m + i, v + i, n - i);
}
#endif

}  // namespace

void FusedAdamStep(torch::optim::Adam& adam, float grad_scale) {
#if defined(__x86_64__)
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#endif
  torch::NoGradGuard no_grad;
  for (auto& group : adam.param_groups()) {
    const auto& options = static_cast<const torch::optim::AdamOptions&>(group.options());
    TORCH_CHECK(!options.amsgrad() && options.weight_decay() == 0.0,
                "FusedAdamStep: AMSGrad and weight decay are not fused");
    const auto [beta1, beta2] = options.betas();
    for (auto& p : group.params()) {
      if (!p.grad().defined()) continue;
      // the state as LibTorch's Adam keeps it (and a checkpoint saves it)
      const std::string key = c10::guts::to_string(p.unsafeGetTensorImpl());
      auto& states = adam.state();
      if (states.find(key) == states.end()) {
        auto fresh = std::make_unique<torch::optim::AdamParamState>();
        fresh->step(0);
        fresh->exp_avg(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        fresh->exp_avg_sq(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        states[key] = std::move(fresh);
      }
      auto& state = static_cast<torch::optim::AdamParamState&>(*states[key]);
      state.step(state.step() + 1);
      const double bias_correction1 = 1 - std::pow(beta1, static_cast<double>(state.step()));
      const double bias_correction2 = 1 - std::pow(beta2, static_cast<double>(state.step()));
      const AdamScalars s{static_cast<float>(beta1),
                          static_cast<float>(1 - beta1),
                          static_cast<float>(beta2),
                          static_cast<float>(1 - beta2),
                          static_cast<float>(std::sqrt(bias_correction2)),
                          static_cast<float>(options.eps()),
                          static_cast<float>(options.lr() / bias_correction1),
                          grad_scale};
      TORCH_CHECK(p.is_contiguous() && p.scalar_type() == torch::kFloat32,
                  "FusedAdamStep: a parameter that is not contiguous float32");
      const torch::Tensor grad = p.grad().contiguous();
      float* pd = p.data_ptr<float>();
      const float* g = grad.data_ptr<float>();
      float* m = state.exp_avg().data_ptr<float>();
      float* v = state.exp_avg_sq().data_ptr<float>();
      at::parallel_for(0, p.numel(), 1 << 15, [&](std::int64_t begin, std::int64_t end) {
#if defined(__x86_64__)
        if (avx2) return AdamRangeAvx2(s, pd + begin, g + begin, m + begin, v + begin, end - begin);
#endif
        AdamRangePortable(s, pd + begin, g + begin, m + begin, v + begin, end - begin);
      });
    }
  }
}

double GradientNorm(const QNetwork& network) {
  double total = 0.0;
  for (const auto& p : network->parameters()) {
    if (!p.grad().defined()) continue;
    const torch::Tensor g = p.grad().contiguous();
    const float* d = g.data_ptr<float>();
    const std::int64_t n = g.numel();
    for (std::int64_t begin = 0; begin < n; begin += 4096) {  // float partial sums, added in double
      float part[8] = {};
      const std::int64_t end = std::min(n, begin + 4096), vec = begin + (end - begin) / 8 * 8;
      for (std::int64_t i = begin; i < vec; i += 8)
        for (int j = 0; j < 8; ++j) part[j] += d[i + j] * d[i + j];
      for (std::int64_t i = vec; i < end; ++i) part[0] += d[i] * d[i];
      for (float x : part) total += x;
    }
  }
  return std::sqrt(total);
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

std::uint64_t WeightsChecksum(const QNetwork& network) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the weights' bytes
  for (const auto& p : network->parameters()) {
    const torch::Tensor t = p.detach().contiguous();
    const auto* bytes = reinterpret_cast<const unsigned char*>(t.data_ptr<float>());
    for (std::size_t k = 0; k < static_cast<std::size_t>(t.numel()) * sizeof(float); ++k) {
      h ^= bytes[k];
      h *= 1099511628211ull;
    }
  }
  return h;
}

namespace {

void SaveArchiveAtomically(torch::serialize::OutputArchive& archive, const fs::path& file) {
  const fs::path tmp = file.string() + ".tmp";
  archive.save_to(tmp.string());
  fs::rename(tmp, file);
}

}  // namespace

void Learner::SaveCheckpoint(const fs::path& dir) const {
  fs::create_directories(dir);
  {
    torch::serialize::OutputArchive a;
    online_->save(a);
    SaveArchiveAtomically(a, dir / "online.pt");
  }
  {
    torch::serialize::OutputArchive a;
    target_->save(a);
    SaveArchiveAtomically(a, dir / "target.pt");
  }
  {
    torch::serialize::OutputArchive a;
    optimizer_->save(a);
    SaveArchiveAtomically(a, dir / "optimizer.pt");
  }
}

namespace {

// After InputArchive has replaced each parameter (it swaps in the file's tensors
// without comparing shapes): every layer as declared, every weight finite.
void CheckWeights(const QNetwork& net, const fs::path& origin) {
  std::int64_t width = net->inputs();
  std::size_t layer = 0;
  for (const auto& item : net->named_parameters()) {
    const std::string& name = item.key();
    const torch::Tensor& t = item.value();
    const std::size_t i = layer / 2;
    const std::int64_t out = i < net->hidden().size() ? net->hidden()[i] : net->actions();
    const bool weight = layer % 2 == 0;
    const std::vector<std::int64_t> expected =
        weight ? std::vector<std::int64_t>{out, width} : std::vector<std::int64_t>{out};
    if (t.sizes().vec() != expected) {
      throw ModelError(fmt::format("{}: tensor {} has shape [{}] but the network the file declares needs [{}]",
                                   origin.string(), name, fmt::join(t.sizes().vec(), ","), fmt::join(expected, ",")));
    }
    if (t.scalar_type() != torch::kFloat32)
      throw ModelError(fmt::format("{}: tensor {} is not float32", origin.string(), name));
    if (!torch::isfinite(t).all().item<bool>())
      throw ModelError(fmt::format("{}: tensor {} holds non-finite weights (NaN or infinity)", origin.string(), name));
    if (!weight) width = out;
    ++layer;
  }
  if (layer != 2 * (net->hidden().size() + 1))
    throw ModelError(fmt::format("{}: {} tensors where the network needs {}", origin.string(), layer,
                                 2 * (net->hidden().size() + 1)));
}

}  // namespace

namespace {

// The first line of what LibTorch says, without its backtrace. LibTorch throws
// c10::Error and also plain std::exceptions (torch::jit::ErrorReport from the
// TorchScript type parser on a damaged file): every kind becomes a ModelError.
std::string FirstLine(const std::exception& e) {
  const auto* c10 = dynamic_cast<const c10::Error*>(&e);
  std::string what = c10 != nullptr ? c10->what_without_backtrace() : e.what();
  const std::size_t start = what.find_first_not_of(" \t\r\n");
  what = start == std::string::npos ? std::string("no message") : what.substr(start);
  what = what.substr(0, what.find('\n'));
  return what.size() > 200 ? what.substr(0, 200) + "..." : what;
}

void LoadInto(torch::nn::Module& module, const fs::path& file) {
  const std::string bytes = ReadModelFile(file, "checkpoint file");
  CheckModelArchive(bytes, file.string());
  try {
    torch::serialize::InputArchive a;
    a.load_from(bytes.data(), bytes.size());
    module.load(a);
  } catch (const std::exception& e) {
    throw ModelError(file.string() + ": does not match the configured network (" + FirstLine(e) + ")");
  }
}

}  // namespace

void Learner::LoadCheckpoint(const fs::path& dir) {
  LoadInto(*online_, dir / "online.pt");
  CheckWeights(online_, dir / "online.pt");
  LoadInto(*target_, dir / "target.pt");
  CheckWeights(target_, dir / "target.pt");
  const fs::path opt = dir / "optimizer.pt";
  const std::string opt_bytes = ReadModelFile(opt, "checkpoint file");
  CheckModelArchive(opt_bytes, opt.string());
  try {
    torch::serialize::InputArchive a;
    a.load_from(opt_bytes.data(), opt_bytes.size());
    optimizer_->load(a);
  } catch (const std::exception& e) {
    throw ModelError(opt.string() + ": cannot be loaded (" + FirstLine(e) + ")");
  }
}

void Learner::InitFromModel(const fs::path& model_file) {
  ModelInfo info;
  QNetwork loaded = LoadModel(model_file, &info);
  CheckArchitecture(loaded, config_.hidden, model_file);
  if (loaded->inputs() != online_->inputs()) {
    if (loaded->inputs() != sim::kObservationSize || config_.observation != sim::ObservationPreset::kExtended) {
      throw ModelError(fmt::format("{}: the model observes {} numbers but learner.observation = {} observes {}",
                                   model_file.string(), loaded->inputs(),
                                   sim::ObservationPresetName(config_.observation), online_->inputs()));
    }
    loaded = WidenInputs(loaded, online_->inputs());
  }
  CopyParameters(loaded, online_);
  SyncTarget();
}

Weights WeightsOf(const QNetwork& network, const std::string& role) {
  Weights w;
  w.info = ModelInfo{role, network->hidden(), network->inputs(), network->actions()};
  torch::NoGradGuard no_grad;
  for (const auto& p : network->parameters()) {
    const torch::Tensor t = p.detach().to(torch::kFloat32).contiguous();
    w.tensors.emplace_back(t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
  }
  return w;
}

void SaveModel(const QNetwork& network, const std::string& role, const fs::path& file, const std::string& provenance) {
  Weights w = WeightsOf(network, role);
  w.provenance = provenance;
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  io::WriteFileAtomically(file, EncodeWeights(w));
}

QNetwork LoadModel(const fs::path& file, ModelInfo* info_out) {
  const Weights w = LoadWeights(file, kAnyObservationPreset, sim::kActionCount);
  QNetwork net(w.info.inputs, w.info.hidden, w.info.actions);
  {
    torch::NoGradGuard no_grad;
    std::size_t k = 0;
    for (auto& p : net->parameters()) {
      const std::vector<float>& t = w.tensors.at(k++);
      // DecodeWeights checked the sizes (from the description) and the finiteness
      if (static_cast<std::int64_t>(t.size()) != p.numel()) throw ModelError(file.string() + ": tensor sizes disagree");
      p.copy_(torch::from_blob(const_cast<float*>(t.data()), p.sizes(), torch::kFloat32));
    }
  }
  net->eval();
  if (info_out != nullptr) *info_out = w.info;
  return net;
}

ModelInfo InspectModel(const fs::path& file) {
  ModelInfo info;
  LoadModel(file, &info);
  return info;
}

QNetwork WidenInputs(const QNetwork& network, std::int64_t inputs) {
  if (inputs < network->inputs()) throw std::invalid_argument("WidenInputs: fewer inputs than the network has");
  QNetwork wide(inputs, network->hidden(), network->actions());
  torch::NoGradGuard no_grad;
  auto from = network->parameters();
  auto to = wide->parameters();
  for (std::size_t k = 0; k < from.size(); ++k) {
    if (k == 0) {  // the first layer's weight, hidden x inputs: new columns zero
      to[k].zero_();
      to[k].narrow(1, 0, network->inputs()).copy_(from[k]);
    } else {
      to[k].copy_(from[k]);
    }
  }
  wide->eval();
  return wide;
}

void CheckArchitecture(const QNetwork& network, const std::vector<std::int64_t>& hidden, const fs::path& origin) {
  if (network->hidden() != hidden) {
    throw ModelError(fmt::format("{}: the model has hidden layers {} but the config expects {} (learner.hidden)",
                                 origin.string(), fmt::join(network->hidden(), ","), fmt::join(hidden, ",")));
  }
}

}  // namespace wingman::rl
