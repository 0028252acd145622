#include "rl/model_io.h"

#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <torch/torch.h>

#include "io/atomic_file.h"
#include "rl/model_inspect.h"
#include "sim/actions.h"

namespace wingman::rl {

namespace fs = std::filesystem;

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
