#include "rl/weights_file.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <fmt/format.h>

#include "rl/stage_files.h"

namespace wingman::rl {

namespace {

constexpr std::uint32_t kVersion = 1;  // no provenance
constexpr std::uint32_t kVersionWithProvenance = 2;

// The file is little-endian; memcpy of native values is only right on such a machine.
static_assert(std::endian::native == std::endian::little, "weights files are little-endian");

template <typename T>
void Put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

// The element count of each tensor of a network, in file order.
std::vector<std::size_t> TensorSizes(const ModelInfo& info) {
  std::vector<std::size_t> sizes;
  std::int64_t width = info.inputs;
  for (std::size_t i = 0; i <= info.hidden.size(); ++i) {
    const std::int64_t out = i < info.hidden.size() ? info.hidden[i] : info.actions;
    sizes.push_back(static_cast<std::size_t>(out * width));
    sizes.push_back(static_cast<std::size_t>(out));
    width = out;
  }
  return sizes;
}

class Reader {
 public:
  Reader(std::string_view bytes, const std::string& origin) : b_(bytes), origin_(origin) {}
  template <typename T>
  T Get(const char* what) {
    Need(sizeof(T), what);
    T value;
    std::memcpy(&value, b_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  std::string_view Take(std::size_t n, const char* what) {
    Need(n, what);
    const std::string_view s = b_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::size_t at() const { return at_; }
  ModelError Fail(const std::string& what) const {
    return ModelError(fmt::format("{}: not a valid Wingman weights file ({})", origin_, what));
  }

 private:
  void Need(std::size_t n, const char* what) const {
    if (n > b_.size() - at_) throw Fail(fmt::format("cut short in {}", what));
  }
  std::string_view b_;
  const std::string& origin_;
  std::size_t at_ = 0;
};

}  // namespace

bool LooksLikeWeights(std::string_view bytes) { return bytes.substr(0, kWeightsMagic.size()) == kWeightsMagic; }

std::string EncodeWeights(const Weights& w) {
  const std::vector<std::size_t> sizes = TensorSizes(w.info);
  if (w.tensors.size() != sizes.size()) throw ModelError("weights: the tensors do not match the description");
  for (std::size_t k = 0; k < sizes.size(); ++k)
    if (w.tensors[k].size() != sizes[k]) throw ModelError("weights: the tensors do not match the description");
  if (w.provenance.size() > kMaxProvenanceBytes) throw ModelError("weights: the provenance is too long");
  std::string out(kWeightsMagic);
  Put(out, w.provenance.empty() ? kVersion : kVersionWithProvenance);
  Put(out, static_cast<std::uint32_t>(w.info.role.size()));
  out += w.info.role;
  Put(out, w.info.inputs);
  Put(out, w.info.actions);
  Put(out, static_cast<std::uint32_t>(w.info.hidden.size()));
  for (std::int64_t width : w.info.hidden) Put(out, width);
  for (const std::vector<float>& t : w.tensors)
    out.append(reinterpret_cast<const char*>(t.data()), t.size() * sizeof(float));
  if (!w.provenance.empty()) {
    Put(out, static_cast<std::uint32_t>(w.provenance.size()));
    out += w.provenance;
  }
  Put(out, Fnv1a64(out));
  return out;
}

Weights DecodeWeights(std::string_view bytes, std::int64_t inputs, std::int64_t actions, const std::string& origin) {
  Reader r(bytes, origin);
  if (!LooksLikeWeights(bytes)) throw r.Fail("it does not start with WINGMANW");
  r.Take(kWeightsMagic.size(), "the magic");
  const auto version = r.Get<std::uint32_t>("the version");
  if (version != kVersion && version != kVersionWithProvenance)
    throw r.Fail(fmt::format("version {}, expected {} or {}", version, kVersion, kVersionWithProvenance));
  Weights w;
  const auto role_len = r.Get<std::uint32_t>("the role");
  if (role_len > 16) throw r.Fail(fmt::format("a {}-byte role", role_len));
  w.info.role = std::string(r.Take(role_len, "the role"));
  w.info.inputs = r.Get<std::int64_t>("the inputs");
  w.info.actions = r.Get<std::int64_t>("the actions");
  const auto layers = r.Get<std::uint32_t>("the hidden layers");
  if (layers == 0 || layers > kMaxHiddenLayers)
    throw r.Fail(fmt::format("{} hidden layers (expected 1 to {})", layers, kMaxHiddenLayers));
  for (std::uint32_t i = 0; i < layers; ++i) w.info.hidden.push_back(r.Get<std::int64_t>("the hidden widths"));
  CheckModelInfo(w.info, inputs, actions, origin);  // bounds every size below
  for (std::size_t n : TensorSizes(w.info)) {
    const std::string_view raw = r.Take(n * sizeof(float), "the weights");
    std::vector<float> t(n);
    std::memcpy(t.data(), raw.data(), raw.size());
    for (float x : t)
      if (!std::isfinite(x)) throw r.Fail("a non-finite weight (NaN or infinity)");
    w.tensors.push_back(std::move(t));
  }
  if (version == kVersionWithProvenance) {
    const auto length = r.Get<std::uint32_t>("the provenance");
    if (length > kMaxProvenanceBytes)
      throw r.Fail(fmt::format("a {}-byte provenance (at most {})", length, kMaxProvenanceBytes));
    w.provenance = std::string(r.Take(length, "the provenance"));
  }
  const std::size_t body = r.at();
  const auto digest = r.Get<std::uint64_t>("the digest");
  if (digest != Fnv1a64(bytes.substr(0, body))) throw r.Fail("the digest does not match the contents");
  if (r.at() != bytes.size()) throw r.Fail(fmt::format("{} bytes after the digest", bytes.size() - r.at()));
  return w;
}

Weights LoadWeights(const std::filesystem::path& file, std::int64_t inputs, std::int64_t actions) {
  const std::string bytes = ReadModelFile(file);
  if (!LooksLikeWeights(bytes)) {
    throw ModelError(file.string() +
                     ": not a Wingman model file (expected a weights file written by wingman train; "
                     "it does not start with WINGMANW)");
  }
  return DecodeWeights(bytes, inputs, actions, file.string());
}

}  // namespace wingman::rl
