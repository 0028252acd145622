#include "rl/learner.h"
#include "rl/adam_step.h"
#include "rl/model_io.h"
#include "rl/onednn_matmul.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "sim/actions.h"
#include "sim/observation.h"

namespace wingman::rl {
namespace {

namespace fs = std::filesystem;

config::LearnerConfig Small(const std::string& algorithm) {
  config::LearnerConfig c;
  c.algorithm = config::ParseAlgorithm(algorithm);
  c.hidden = {16, 16};
  c.batch_size = 8;
  c.learning_rate = 1e-3;
  c.seed = 3;
  return c;
}

torch::Tensor RandomObs(std::int64_t n, std::uint64_t seed) {
  torch::manual_seed(seed);
  return torch::rand({n, sim::kObservationSize}) * 2 - 1;
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wingman_learner_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Learner, DoubleDqnTargetUsesTheOnlineArgmaxAndTheTargetValue) {
  Learner learner(Small("double_dqn"));
  // make the target network differ from the online one
  {
    torch::NoGradGuard g;
    for (auto& p : learner.target()->parameters()) p.add_(torch::randn_like(p) * 0.5);
  }
  const torch::Tensor next = RandomObs(8, 11);
  const torch::Tensor rewards = torch::tensor({1.f, -1.f, 0.5f, 0.f, 2.f, 3.f, -2.f, 0.25f});
  const torch::Tensor terminals = torch::tensor({0.f, 1.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f});
  const torch::Tensor y = learner.Targets(rewards, next, terminals);
  torch::NoGradGuard g;
  const torch::Tensor q_online = learner.online()->forward(next);
  const torch::Tensor q_target = learner.target()->forward(next);
  int differs_from_dqn = 0;
  for (int i = 0; i < 8; ++i) {
    const auto a = q_online[i].argmax().item<std::int64_t>();
    const float expected =
        rewards[i].item<float>() + 0.95f * (1.0f - terminals[i].item<float>()) * q_target[i][a].item<float>();
    EXPECT_NEAR(y[i].item<float>(), expected, 1e-5) << i;
    const float dqn =
        rewards[i].item<float>() + 0.95f * (1.0f - terminals[i].item<float>()) * q_target[i].max().item<float>();
    differs_from_dqn += std::abs(dqn - expected) > 1e-6 ? 1 : 0;
  }
  EXPECT_GT(differs_from_dqn, 0);  // the batch tells Double DQN from DQN
}

TEST(Learner, DqnTargetUsesTheTargetMax) {
  Learner learner(Small("dqn"));
  const torch::Tensor next = RandomObs(4, 12);
  const torch::Tensor rewards = torch::tensor({1.f, 0.f, 0.f, -1.f});
  const torch::Tensor terminals = torch::tensor({0.f, 0.f, 1.f, 0.f});
  const torch::Tensor y = learner.Targets(rewards, next, terminals);
  torch::NoGradGuard g;
  const torch::Tensor max_q = std::get<0>(learner.target()->forward(next).max(1));
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(y[i].item<float>(),
                rewards[i].item<float>() + 0.95f * (1.f - terminals[i].item<float>()) * max_q[i].item<float>(), 1e-5);
}

TEST(Learner, FusedAdamStepIsLibTorchsAdamToFloatRounding) {
  torch::manual_seed(4);
  QNetwork a(sim::kObservationSize, std::vector<std::int64_t>{64, 32}, sim::kActionCount);
  QNetwork b(sim::kObservationSize, std::vector<std::int64_t>{64, 32}, sim::kActionCount);
  CopyParameters(a, b);
  torch::optim::Adam libtorch(a->parameters(), torch::optim::AdamOptions(1e-2));
  torch::optim::Adam fused(b->parameters(), torch::optim::AdamOptions(1e-2));
  for (int step = 0; step < 5; ++step) {
    const torch::Tensor x = RandomObs(32, 50 + step);
    for (auto* net : {&a, &b}) {
      (*net)->zero_grad();
      (*net)->forward(x).pow(2).mean().backward();
    }
    libtorch.step();
    FusedAdamStep(fused);
  }
  const auto pa = a->parameters(), pb = b->parameters();
  double moved = 0.0;
  for (std::size_t k = 0; k < pa.size(); ++k) {
    EXPECT_TRUE(torch::allclose(pa[k], pb[k], 1e-5, 1e-6)) << "parameter " << k;
    moved += (pa[k] - pb[k]).abs().max().item<double>();
  }
  // the state is LibTorch's, so a checkpoint saves and resumes it: same steps, same moments
  for (std::size_t k = 0; k < pa.size(); ++k) {
    const auto& state = static_cast<torch::optim::AdamParamState&>(
        *fused.state().at(c10::guts::to_string(pb[k].unsafeGetTensorImpl())));
    const auto& expected = static_cast<torch::optim::AdamParamState&>(
        *libtorch.state().at(c10::guts::to_string(pa[k].unsafeGetTensorImpl())));
    EXPECT_EQ(state.step(), expected.step());
    EXPECT_TRUE(torch::allclose(state.exp_avg(), expected.exp_avg(), 1e-5, 1e-7)) << k;
    EXPECT_TRUE(torch::allclose(state.exp_avg_sq(), expected.exp_avg_sq(), 1e-5, 1e-9)) << k;
  }
  EXPECT_LT(moved, 1e-4);
}

TEST(Learner, ClippingFoldedIntoAdamIsClipGradNormThenAdam) {
  torch::manual_seed(5);
  QNetwork a(sim::kObservationSize, std::vector<std::int64_t>{64, 32}, sim::kActionCount);
  QNetwork b(sim::kObservationSize, std::vector<std::int64_t>{64, 32}, sim::kActionCount);
  CopyParameters(a, b);
  torch::optim::Adam libtorch(a->parameters(), torch::optim::AdamOptions(1e-2));
  torch::optim::Adam fused(b->parameters(), torch::optim::AdamOptions(1e-2));
  const double max_norm = 0.005;  // below the gradients' norm: every step clips, each by its own factor
  for (int step = 0; step < 5; ++step) {
    const torch::Tensor x = RandomObs(32, 70 + step);
    for (auto* net : {&a, &b}) {
      (*net)->zero_grad();
      (*net)->forward(x).pow(2).mean().backward();
    }
    const double norm = GradientNorm(b);
    const double expected_norm = torch::nn::utils::clip_grad_norm_(a->parameters(), max_norm);
    EXPECT_NEAR(norm, expected_norm, 1e-5 * expected_norm);
    ASSERT_GT(norm, max_norm);
    libtorch.step();
    FusedAdamStep(fused, static_cast<float>(max_norm / (norm + 1e-6)));
  }
  const auto pa = a->parameters(), pb = b->parameters();
  for (std::size_t k = 0; k < pa.size(); ++k)
    EXPECT_TRUE(torch::allclose(pa[k], pb[k], 1e-5, 1e-6)) << "parameter " << k;
}

// A random batch of n transitions (importance weights in (0.5, 1]).
Batch RandomBatchOf(std::int64_t n, std::uint64_t seed) {
  Batch b;
  const torch::Tensor obs = RandomObs(n, seed), next = RandomObs(n, seed + 1);
  b.obs.assign(obs.data_ptr<float>(), obs.data_ptr<float>() + obs.numel());
  b.next_obs.assign(next.data_ptr<float>(), next.data_ptr<float>() + next.numel());
  for (std::int64_t i = 0; i < n; ++i) {
    b.indices.push_back(static_cast<std::size_t>(i));
    b.generations.push_back(0);
    b.actions.push_back(i % sim::kActionCount);
    b.rewards.push_back(static_cast<float>((i % 5) - 2) * 3.0f);
    b.terminals.push_back(i % 7 == 0 ? 1.0f : 0.0f);
    b.weights.push_back(0.5f + 0.5f * static_cast<float>(i % 4 + 1) / 4.0f);
  }
  return b;
}

TEST(Learner, TheLargeMarginLossRanksTheFlownActionAboveTheRefusedOne) {
  config::LearnerConfig c = Small("double_dqn");
  Batch b = RandomBatchOf(8, 41);
  b.weights.assign(8, 1.0f);
  Learner plain(c);
  std::vector<float> td;
  b.refused.assign(8, -1);
  b.preferred.assign(8, -1);
  c.margin_loss_weight = 5.0;
  c.margin_loss_gap = 100.0;  // far beyond any Q-value gap of a fresh network: every hinge is active
  Learner taught(c);
  // nothing refused: the same loss as without the margin
  EXPECT_DOUBLE_EQ(Learner(c).Update(b, td).loss, Learner(Small("double_dqn")).Update(b, td).loss);
  b.preferred = b.actions;
  for (std::size_t i = 0; i < b.size(); ++i) b.refused[i] = (b.actions[i] + 1) % sim::kActionCount;
  const double with = Learner(c).Update(b, td).loss;
  const double without = plain.Update(b, td).loss;
  EXPECT_GT(with, without + 5.0 * 50.0);  // each hinge about 100, weighted 5, averaged over the batch
  // a few updates with the margin open the gap Q(s, flown) - Q(s, refused)
  auto gap = [&](Learner& l) {
    torch::NoGradGuard no_grad;
    const torch::Tensor obs = torch::from_blob(b.obs.data(), {8, sim::kObservationSize}).clone();
    const torch::Tensor q = l.online()->forward(obs);
    double sum = 0.0;
    for (std::int64_t i = 0; i < 8; ++i) sum += q[i][b.actions[i]].item<double>() - q[i][b.refused[i]].item<double>();
    return sum / 8.0;
  };
  const double before = gap(taught);
  Learner untaught(Small("double_dqn"));
  for (int k = 0; k < 20; ++k) {
    taught.Update(b, td);
    untaught.Update(b, td);
  }
  // (measured: 0.006 before, 0.103 taught, -0.014 untaught)
  EXPECT_GT(gap(taught), before + 0.05);
  EXPECT_GT(gap(taught), gap(untaught) + 0.05);
}

TEST(Learner, ImitationMakesTheLabelTheFirstChoiceAndIgnoresTheRewards) {
  config::LearnerConfig c = Small("double_dqn");
  c.loss = config::Loss::kImitation;
  c.learning_rate = 3e-3;
  Batch b = RandomBatchOf(8, 43);
  b.weights.assign(8, 1.0f);
  b.refused.assign(8, -1);
  b.preferred.resize(8);
  for (std::size_t i = 0; i < b.size(); ++i)
    b.preferred[i] = static_cast<std::int64_t>((3 * i + 1) % sim::kActionCount);
  b.preferred[7] = -1;  // a sample without a label adds nothing
  auto agreement = [&](Learner& l) {
    torch::NoGradGuard no_grad;
    const torch::Tensor obs = torch::from_blob(b.obs.data(), {8, sim::kObservationSize}).clone();
    const torch::Tensor best = l.online()->forward(obs).argmax(1);
    int agree = 0;
    for (std::int64_t i = 0; i < 7; ++i) agree += best[i].item<std::int64_t>() == b.preferred[i] ? 1 : 0;
    return agree;
  };
  Learner a(c), same(c);
  std::vector<float> td;
  // a fresh network's loss is about log(15) per labelled sample, 7 of 8 averaged
  const double first = a.Update(b, td).loss;
  EXPECT_NEAR(first, 7.0 / 8.0 * std::log(15.0), 0.2);
  EXPECT_DOUBLE_EQ(td[7], 0.0);
  EXPECT_GT(td[0], 1.0);
  // the rewards play no part
  for (float& r : b.rewards) r += 100.0f;
  EXPECT_DOUBLE_EQ(same.Update(b, td).loss, first);
  const int before = agreement(a);
  for (int k = 0; k < 200; ++k) a.Update(b, td);
  EXPECT_LT(before, 7);
  EXPECT_EQ(agreement(a), 7);
  b.preferred.clear();
  EXPECT_THROW(a.Update(b, td), std::invalid_argument);
}

// The learner's updates written with autograd on copies of its networks,
// LibTorch's clip_grad_norm_ and torch::optim::Adam: the weights it should reach.
// Several steps, since one Adam step from a fresh state hardly sees a gradient's
// scale (m / sqrt(v)), and clipping is a scale.
class AutogradLearner {
 public:
  AutogradLearner(Learner& learner, const config::LearnerConfig& c)
      : c_(c),
        online_(sim::kObservationSize, c.hidden, sim::kActionCount),
        target_(sim::kObservationSize, c.hidden, sim::kActionCount) {
    CopyParameters(learner.online(), online_);
    CopyParameters(learner.target(), target_);
    adam_ = std::make_unique<torch::optim::Adam>(online_->parameters(), torch::optim::AdamOptions(c.learning_rate));
  }

  void Update(const Batch& b) {
    const auto n = static_cast<std::int64_t>(b.size());
    auto f = [](const std::vector<float>& v, std::int64_t rows, std::int64_t cols) {
      return torch::from_blob(const_cast<float*>(v.data()), {rows, cols}).clone();
    };
    const torch::Tensor obs = f(b.obs, n, sim::kObservationSize), next = f(b.next_obs, n, sim::kObservationSize);
    const torch::Tensor r = f(b.rewards, n, 1).squeeze(1), done = f(b.terminals, n, 1).squeeze(1),
                        w = f(b.weights, n, 1).squeeze(1);
    const torch::Tensor a = torch::tensor(b.actions, torch::kInt64).unsqueeze(1);
    torch::Tensor y;
    {
      torch::NoGradGuard no_grad;
      const torch::Tensor best = online_->forward(next).argmax(1, true);
      y = r + static_cast<float>(c_.gamma) * (1.0f - done) * target_->forward(next).gather(1, best).squeeze(1);
    }
    adam_->zero_grad();
    const torch::Tensor q = online_->forward(obs).gather(1, a).squeeze(1);
    namespace F = torch::nn::functional;
    (w * F::huber_loss(q, y, F::HuberLossFuncOptions().reduction(torch::kNone).delta(c_.huber_delta)))
        .mean()
        .backward();
    clip_norms_.push_back(torch::nn::utils::clip_grad_norm_(online_->parameters(), c_.grad_clip_norm));
    adam_->step();
  }

  std::vector<torch::Tensor> weights() { return online_->parameters(); }
  const std::vector<double>& norms() const { return clip_norms_; }

 private:
  config::LearnerConfig c_;
  QNetwork online_, target_;
  std::unique_ptr<torch::optim::Adam> adam_;
  std::vector<double> clip_norms_;
};

TEST(Learner, UpdatesAreAutogradsClippedAdamStepsWithAndWithoutClipping) {
  for (const double clip : {1e6, 1e-2}) {  // never clips; always clips, each step by its own factor
    config::LearnerConfig c = Small("double_dqn");
    c.hidden = {64, 48};  // the wide layers' BLAS path and the narrow output layer
    c.grad_clip_norm = clip;
    Learner learner(c);
    {
      torch::NoGradGuard no_grad;  // a target that differs from the online network
      for (auto& p : learner.target()->parameters()) p.mul_(0.5);
    }
    AutogradLearner reference(learner, c);
    std::vector<float> td;
    for (int step = 0; step < 4; ++step) {
      const Batch b = RandomBatchOf(40, 31 + 10 * step);
      reference.Update(b);
      learner.Update(b, td);
    }
    for (double norm : reference.norms()) {
      if (clip < 1.0) {
        EXPECT_GT(norm, clip);
      }
    }
    const auto got = learner.online()->parameters(), expected = reference.weights();
    for (std::size_t k = 0; k < got.size(); ++k)
      EXPECT_TRUE(torch::allclose(got[k], expected[k], 1e-4, 1e-6)) << "clip " << clip << ", parameter " << k;
  }
}

void ExpectUpdatesReduceTheLossOnAFixedBatch(const config::LearnerConfig& config) {
  Learner learner(config);
  Batch b;
  const torch::Tensor obs = RandomObs(8, 13);
  for (int i = 0; i < 8; ++i) {
    b.indices.push_back(i);
    b.generations.push_back(i + 1);
    for (int k = 0; k < sim::kObservationSize; ++k) {
      b.obs.push_back(obs[i][k].item<float>());
      b.next_obs.push_back(obs[i][k].item<float>());
    }
    b.actions.push_back(i % sim::kActionCount);
    b.rewards.push_back(1.0f);
    b.terminals.push_back(1.0f);  // y = r exactly
    b.weights.push_back(1.0f);
  }
  std::vector<float> td;
  const double first = learner.Update(b, td).loss;
  for (int k = 0; k < 200; ++k) learner.Update(b, td);
  const double last = learner.Update(b, td).loss;
  EXPECT_LT(last, 0.01 * first);
  EXPECT_EQ(td.size(), 8u);
  EXPECT_EQ(learner.updates(), 202);
}

TEST(Learner, UpdatesReduceTheLossOnAFixedBatch) { ExpectUpdatesReduceTheLossOnAFixedBatch(Small("double_dqn")); }

TEST(Learner, Bf16UpdatesReduceTheLossOnAFixedBatch) {
  if (OneDnnMatmulKernel(/*bf16=*/true) == "unavailable") GTEST_SKIP() << "no bf16 matmul on this CPU";
  config::LearnerConfig c = Small("double_dqn");
  c.hidden = {64, 48};  // wide enough for the GEMM in the forward pass too
  c.precision = config::Precision::kBf16;
  ExpectUpdatesReduceTheLossOnAFixedBatch(c);
  // and bf16 it was: one update from the same weights on the same batch lands elsewhere than fp32's
  config::LearnerConfig fp32 = c;
  fp32.precision = config::Precision::kFp32;
  Learner a(c), b(fp32);
  const Batch batch = RandomBatchOf(40, 77);
  std::vector<float> td;
  a.Update(batch, td);
  b.Update(batch, td);
  EXPECT_NE(WeightsChecksum(a.online()), WeightsChecksum(b.online()));
}

TEST(Learner, CheckpointRoundTripGivesIdenticalOutputs) {
  const fs::path dir = TempDir("checkpoint");
  Learner a(Small("meaddqn_per"));
  const torch::Tensor obs = RandomObs(5, 14);
  a.SaveCheckpoint(dir);
  config::LearnerConfig other = Small("meaddqn_per");
  other.seed = 99;  // different initial weights
  Learner b(other);
  torch::NoGradGuard g;
  EXPECT_FALSE(torch::equal(a.online()->forward(obs), b.online()->forward(obs)));
  b.LoadCheckpoint(dir);
  EXPECT_TRUE(torch::equal(a.online()->forward(obs), b.online()->forward(obs)));
  EXPECT_TRUE(torch::equal(a.target()->forward(obs), b.target()->forward(obs)));
  fs::remove_all(dir);
}

TEST(Learner, ModelFileRoundTripAndItsErrors) {
  const fs::path dir = TempDir("model");
  Learner a(Small("meaddqn_per"));
  SaveModel(a.online(), "pursuit", dir / "m.pt");
  ModelInfo info;
  QNetwork loaded = LoadModel(dir / "m.pt", &info);
  EXPECT_EQ(info.role, "pursuit");
  EXPECT_EQ(info.hidden, (std::vector<std::int64_t>{16, 16}));
  const torch::Tensor obs = RandomObs(3, 15);
  torch::NoGradGuard g;
  EXPECT_TRUE(torch::equal(a.online()->forward(obs), loaded->forward(obs)));

  // a mismatched architecture is one clear error
  try {
    CheckArchitecture(loaded, {512, 1024, 512}, dir / "m.pt");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("hidden layers 16,16 but the config expects 512,1024,512"), std::string::npos)
        << e.what();
  }
  config::LearnerConfig big = Small("meaddqn_per");
  big.hidden = {32};
  Learner b(big);
  EXPECT_THROW(b.InitFromModel(dir / "m.pt"), ModelError);
  // a missing file and a file that is no model
  EXPECT_THROW(LoadModel(dir / "absent.pt"), ModelError);
  std::ofstream(dir / "junk.pt") << "not a model";
  try {
    LoadModel(dir / "junk.pt");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("not a Wingman model file"), std::string::npos) << e.what();
  }
  // a checkpoint from another architecture
  a.SaveCheckpoint(dir / "ckpt");
  EXPECT_THROW(b.LoadCheckpoint(dir / "ckpt"), ModelError);
  fs::remove_all(dir);
}

TEST(Learner, APaperModelStartsAnExtendedLearnerFlyingAsBefore) {
  const fs::path dir = TempDir("widen");
  Learner paper(Small("meaddqn_per"));
  SaveModel(paper.online(), "pursuit", dir / "paper.pt");
  config::LearnerConfig ext_config = Small("meaddqn_per");
  ext_config.observation = sim::ObservationPreset::kExtended;
  Learner extended(ext_config);
  EXPECT_EQ(extended.online()->inputs(), sim::kExtendedObservationSize);
  extended.InitFromModel(dir / "paper.pt");
  // the paper's 13 numbers, then anything in the 20 added ones: the same Q-values
  const torch::Tensor obs = RandomObs(6, 21);
  torch::manual_seed(22);
  const torch::Tensor wide = torch::cat({obs, torch::rand({6, 20}) * 4 - 2}, 1);
  torch::NoGradGuard g;
  EXPECT_TRUE(torch::allclose(paper.online()->forward(obs), extended.online()->forward(wide), 1e-6, 1e-6));
  EXPECT_TRUE(torch::allclose(paper.online()->forward(obs), extended.target()->forward(wide), 1e-6, 1e-6));
  // and it learns to use them: one update moves the added columns
  const torch::Tensor added_before = extended.online()->parameters()[0].narrow(1, 13, 20).clone();
  EXPECT_EQ(added_before.abs().max().item<float>(), 0.0f);
  Batch b;
  for (int i = 0; i < 8; ++i) {
    b.indices.push_back(i);
    b.generations.push_back(i + 1);
    for (int k = 0; k < sim::kExtendedObservationSize; ++k) {
      b.obs.push_back(wide[i % 6][k].item<float>());
      b.next_obs.push_back(wide[(i + 1) % 6][k].item<float>());
    }
    b.actions.push_back(i % sim::kActionCount);
    b.rewards.push_back(1.0f);
    b.terminals.push_back(0.0f);
    b.weights.push_back(1.0f);
  }
  std::vector<float> td;
  {
    torch::AutoGradMode enable(true);
    extended.Update(b, td);
  }
  EXPECT_GT(extended.online()->parameters()[0].narrow(1, 13, 20).abs().max().item<float>(), 0.0f);

  // an extended model cannot start a paper learner
  SaveModel(extended.online(), "pursuit", dir / "extended.pt");
  Learner other(Small("meaddqn_per"));
  try {
    other.InitFromModel(dir / "extended.pt");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("observes 33 numbers but learner.observation = paper observes 13"),
              std::string::npos)
        << e.what();
  }
  ModelInfo info;
  EXPECT_EQ(LoadModel(dir / "extended.pt", &info)->inputs(), 33);
  EXPECT_EQ(info.inputs, 33);

  // an extended model starts a proximity learner the same way: its 33, then 4 added
  config::LearnerConfig near_config = Small("meaddqn_per");
  near_config.observation = sim::ObservationPreset::kProximity;
  Learner proximity(near_config);
  EXPECT_EQ(proximity.online()->inputs(), sim::kProximityObservationSize);
  proximity.InitFromModel(dir / "extended.pt");
  const torch::Tensor wider = torch::cat({wide, torch::rand({6, 4}) * 2 - 1}, 1);
  EXPECT_TRUE(torch::allclose(extended.online()->forward(wide), proximity.online()->forward(wider), 1e-6, 1e-6));
  // and a proximity model cannot start an extended learner
  SaveModel(proximity.online(), "pursuit", dir / "proximity.pt");
  EXPECT_THROW(extended.InitFromModel(dir / "proximity.pt"), ModelError);
  fs::remove_all(dir);
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string ModelErrorOf(const fs::path& file) {
  try {
    LoadModel(file);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

TEST(Learner, ModelFilesAreWeightsFilesAndLibTorchArchivesAreRefused) {
  const fs::path dir = TempDir("formats");
  Learner a(Small("meaddqn_per"));
  SaveModel(a.online(), "bait", dir / "m.pt");
  EXPECT_EQ(Slurp(dir / "m.pt").substr(0, 8), "WINGMANW");
  // a LibTorch archive (the format before) is code to LibTorch's reader: never opened
  torch::serialize::OutputArchive archive;
  a.online()->save(archive);
  archive.save_to((dir / "archive.pt").string());
  EXPECT_NE(ModelErrorOf(dir / "archive.pt").find("it does not start with WINGMANW"), std::string::npos)
      << ModelErrorOf(dir / "archive.pt");
  // the inputs the whole-load fuzzer found (fuzz/regressions/model_load/): one crashed LibTorch's
  // TorchScript parser, the other made it throw an exception type the loader let escape
  for (const char* name : {"libtorch-segv-parse-class-constant.pt", "torchscript-type-name.pt"}) {
    const fs::path file = fs::path(WINGMAN_SOURCE_DIR) / "fuzz" / "regressions" / "model_load" / name;
    EXPECT_NE(ModelErrorOf(file).find("not a Wingman model file"), std::string::npos) << ModelErrorOf(file);
  }
  // a NaN weight
  QNetwork nan_net(sim::kObservationSize, std::vector<std::int64_t>{16}, sim::kActionCount);
  {
    torch::NoGradGuard g;
    nan_net->named_parameters()["fc1.bias"][3] = std::numeric_limits<float>::quiet_NaN();
  }
  SaveModel(nan_net, "pursuit", dir / "nan.pt");
  EXPECT_NE(ModelErrorOf(dir / "nan.pt").find("non-finite weight"), std::string::npos) << ModelErrorOf(dir / "nan.pt");
  // a role that is neither
  SaveModel(a.online(), "spy", dir / "role.pt");
  EXPECT_NE(ModelErrorOf(dir / "role.pt").find("expected pursuit or bait"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Learner, ANonFiniteLossStopsTheUpdateBeforeTheWeightsChange) {
  Learner learner(Small("meaddqn_per"));
  Batch b;
  for (int i = 0; i < 4; ++i) {
    b.indices.push_back(i);
    b.generations.push_back(1);
    for (int k = 0; k < sim::kObservationSize; ++k) {
      b.obs.push_back(0.1f * k);
      b.next_obs.push_back(0.1f * k);
    }
    b.actions.push_back(i);
    b.rewards.push_back(i == 2 ? std::numeric_limits<float>::quiet_NaN() : 1.0f);
    b.terminals.push_back(0.0f);
    b.weights.push_back(1.0f);
  }
  const torch::Tensor obs = RandomObs(3, 16);
  torch::Tensor before;
  {
    torch::NoGradGuard g;
    before = learner.online()->forward(obs).clone();
  }
  std::vector<float> td;
  try {
    learner.Update(b, td);
    FAIL() << "a NaN reward must stop the update";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("update 1: the loss is nan"), std::string::npos) << e.what();
  }
  EXPECT_EQ(learner.updates(), 0);
  torch::NoGradGuard g;
  EXPECT_TRUE(torch::equal(before, learner.online()->forward(obs)));
}

TEST(ShippedModels, LoadWithThePaperArchitecture) {
  for (const char* name : {"pursuit.pt", "pursuit-basic.pt"}) {
    const fs::path file = fs::path(WINGMAN_SOURCE_DIR) / "models" / name;
    ModelInfo info;
    QNetwork net = LoadModel(file, &info);
    EXPECT_EQ(info.role, "pursuit") << name;
    CheckArchitecture(net, config::LearnerConfig{}.hidden, file);
    torch::NoGradGuard g;
    EXPECT_TRUE(torch::isfinite(net->forward(RandomObs(4, 16))).all().item<bool>()) << name;
  }
}

}  // namespace
}  // namespace wingman::rl
