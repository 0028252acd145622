// The learner's checkpoints (online, target and optimizer, each a LibTorch
// archive written atomically) and its start from a model file.
#include <exception>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "rl/learner.h"
#include "rl/model_archive.h"
#include "rl/model_io.h"
#include "sim/observation.h"

namespace wingman::rl {

namespace fs = std::filesystem;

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
    // each preset begins with the one before it: a narrower model is widened with zero weights
    if (loaded->inputs() > online_->inputs() || !sim::PresetOfSize(loaded->inputs()).has_value()) {
      throw ModelError(fmt::format("{}: the model observes {} numbers but learner.observation = {} observes {}",
                                   model_file.string(), loaded->inputs(),
                                   sim::ObservationPresetName(config_.observation), online_->inputs()));
    }
    loaded = WidenInputs(loaded, online_->inputs());
  }
  CopyParameters(loaded, online_);
  SyncTarget();
}

}  // namespace wingman::rl
