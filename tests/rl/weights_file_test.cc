#include "rl/weights_file.h"

#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <limits>
#include <string>

namespace wingman::rl {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

// A 13-4-15 network with recognisable weights.
Weights Small() {
  Weights w;
  w.info = ModelInfo{"pursuit", {4}, 13, 15};
  w.tensors = {std::vector<float>(4 * 13), std::vector<float>(4), std::vector<float>(15 * 4), std::vector<float>(15)};
  float x = 0.0f;
  for (auto& t : w.tensors)
    for (float& v : t) v = (x += 0.25f);
  return w;
}

// Offsets in the file of Small(): magic 8, version 4, role length 4, "pursuit" 7, inputs 8, actions 8, layers 4.
constexpr std::size_t kLayersAt = 8 + 4 + 4 + 7 + 8 + 8;
constexpr std::size_t kWidthAt = kLayersAt + 4;

std::string Decode(const std::string& bytes) {
  return ErrorOf([&] { DecodeWeights(bytes, 13, 15, "m.pt"); });
}

TEST(WeightsFile, RoundTripsExactly) {
  const Weights w = Small();
  const std::string bytes = EncodeWeights(w);
  EXPECT_TRUE(LooksLikeWeights(bytes));
  const Weights back = DecodeWeights(bytes, 13, 15, "m.pt");
  EXPECT_EQ(back.info.role, "pursuit");
  EXPECT_EQ(back.info.hidden, w.info.hidden);
  EXPECT_EQ(back.tensors, w.tensors);
}

TEST(WeightsFile, EveryDamageIsOneClearError) {
  const std::string good = EncodeWeights(Small());
  EXPECT_NE(Decode("PK\x03\x04 a zip").find("does not start with WINGMANW"), std::string::npos);
  EXPECT_NE(Decode(good.substr(0, good.size() - 9)).find("cut short"), std::string::npos);
  EXPECT_NE(Decode(good + "x").find("after the digest"), std::string::npos);
  std::string flipped = good;
  flipped[kWidthAt + 40] ^= 1;  // a weight byte
  EXPECT_NE(Decode(flipped).find("digest does not match"), std::string::npos) << Decode(flipped);
  // a layer 10^9 wide: refused from the description, before any allocation
  std::string wide = good;
  const std::int64_t huge = 1000000000;
  std::memcpy(wide.data() + kWidthAt, &huge, sizeof huge);
  EXPECT_NE(Decode(wide).find("widths from 1 to 4096"), std::string::npos) << Decode(wide);
  std::string deep = good;
  const std::uint32_t layers = 9;
  std::memcpy(deep.data() + kLayersAt, &layers, sizeof layers);
  EXPECT_NE(Decode(deep).find("9 hidden layers"), std::string::npos) << Decode(deep);
  // 16 outputs where the action table has 15
  EXPECT_NE(ErrorOf([&] { DecodeWeights(good, 13, 14, "m.pt"); }).find("expected 13 to 14"), std::string::npos);
  // any preset: 13, 33 or 37 inputs load, 14 is named against all three
  EXPECT_EQ(DecodeWeights(good, kAnyObservationPreset, 15, "m.pt").info.inputs, 13);
  Weights fourteen = Small();
  fourteen.info.inputs = 14;
  fourteen.tensors[0].resize(4 * 14);
  EXPECT_NE(ErrorOf([&] {
              DecodeWeights(EncodeWeights(fourteen), kAnyObservationPreset, 15, "m.pt");
            }).find("maps 14 observations to 15 actions; expected 13 (paper), 33 (extended) or 37 (proximity) to 15"),
            std::string::npos);
  Weights nan = Small();
  nan.tensors[1][2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(Decode(EncodeWeights(nan)).find("non-finite weight"), std::string::npos);
  Weights ragged = Small();
  ragged.tensors[0].pop_back();
  EXPECT_THROW(EncodeWeights(ragged), ModelError);
}

TEST(WeightsFile, ProvenanceTravelsInVersionTwoAndVersionOneStillReads) {
  Weights w = Small();
  const std::string v1 = EncodeWeights(w);
  EXPECT_EQ(v1[8], 1);  // no provenance: version 1, the bytes of before
  EXPECT_TRUE(DecodeWeights(v1, 13, 15, "m.pt").provenance.empty());
  w.provenance = R"({"stage":"pursuit-straight","seed":7})";
  const std::string v2 = EncodeWeights(w);
  EXPECT_EQ(v2[8], 2);
  const Weights back = DecodeWeights(v2, 13, 15, "m.pt");
  EXPECT_EQ(back.provenance, w.provenance);
  EXPECT_EQ(back.tensors, w.tensors);
  // cut inside the provenance, or a length past the end: one line naming the file
  EXPECT_NE(Decode(v2.substr(0, v2.size() - 20)).find("m.pt: not a valid Wingman weights file"), std::string::npos);
  std::string huge = v2;
  const std::size_t length_at = v2.size() - 8 - w.provenance.size() - 4;
  const std::uint32_t too_long = 0xFFFFFFF0u;
  std::memcpy(huge.data() + length_at, &too_long, 4);
  EXPECT_NE(Decode(huge).find("provenance"), std::string::npos) << Decode(huge);
}

}  // namespace
}  // namespace wingman::rl
