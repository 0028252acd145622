#include "rl/provenance.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "rl/stage_files.h"
#include "rl/weights_file.h"

namespace wingman::rl {
namespace {

namespace fs = std::filesystem;

void WriteModel(const fs::path& file, const std::string& provenance) {
  Weights w;
  w.info = ModelInfo{"pursuit", {4}, 13, 15};
  w.tensors = {std::vector<float>(4 * 13, 0.5f), std::vector<float>(4), std::vector<float>(15 * 4),
               std::vector<float>(15)};
  w.provenance = provenance;
  std::ofstream(file, std::ios::binary) << EncodeWeights(w);
}

std::string Bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Provenance, AModelNamesItsChainBackToRandomWeights) {
  const fs::path dir = fs::temp_directory_path() / ("wingman_provenance_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  StageProvenance first;
  first.stage = "pursuit-straight";
  first.settings_toml = "[learner]\nseed = 4\n";
  first.settings_digest = "00000000000000aa";
  first.seed = 4;
  first.env_steps = 2000;
  first.wall_s = 12.5;
  WriteModel(dir / "a.pt", ProvenanceJson(first));
  StageProvenance second = first;
  second.stage = "pursuit-circle";
  second.platform = "mlp avx2, blas Haswell, 1 thread";
  second.init_model = dir / "a.pt";
  WriteModel(dir / "b.pt", ProvenanceJson(second));

  const nlohmann::json p = ReadProvenance(dir / "b.pt");
  EXPECT_EQ(p["stage"], "pursuit-circle");
  EXPECT_EQ(p["commit"], BuildCommit());
  EXPECT_EQ(p["seed"], 4);
  EXPECT_EQ(p["settings_toml"], first.settings_toml);
  EXPECT_EQ(p["init_model"]["digest"], Digest(Bytes(dir / "a.pt")));  // the parent's bytes
  EXPECT_EQ(p["init_model"]["provenance"]["stage"], "pursuit-straight");
  EXPECT_TRUE(p["init_model"]["provenance"]["init_model"].is_null());  // it started from random weights
  EXPECT_TRUE(p["partner_model"].is_null());

  const std::string info = DescribeModel(dir / "b.pt");
  const auto first_at = info.find("stage pursuit-straight"), second_at = info.find("stage pursuit-circle");
  ASSERT_NE(first_at, std::string::npos) << info;
  ASSERT_NE(second_at, std::string::npos) << info;
  EXPECT_LT(first_at, second_at);  // from the first stage on
  EXPECT_NE(info.find("from random weights"), std::string::npos) << info;
  EXPECT_NE(info.find("settings digest 00000000000000aa"), std::string::npos) << info;
  EXPECT_NE(info.find("; on mlp avx2, blas Haswell, 1 thread"), std::string::npos) << info;
  EXPECT_TRUE(p["init_model"]["provenance"]["platform"].is_null());  // recorded by training only

  WriteModel(dir / "old.pt", "");  // trained before models recorded it
  EXPECT_TRUE(ReadProvenance(dir / "old.pt").is_null());
  EXPECT_NE(DescribeModel(dir / "old.pt").find("no provenance"), std::string::npos);
  WriteModel(dir / "bad.pt", "{not json");
  EXPECT_THROW(ReadProvenance(dir / "bad.pt"), ModelError);
  EXPECT_THROW(ReadProvenance(dir / "absent.pt"), ModelError);
  fs::remove_all(dir);
}

// Two files with the same weights and other provenance (two deterministic runs)
// share the weights' digest, not the file's.
TEST(Provenance, TheWeightsDigestCoversTheWeightsAlone) {
  const fs::path dir = fs::temp_directory_path() / ("wingman_weights_digest_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  WriteModel(dir / "a.pt", R"({"stage": "pursuit-straight", "wall_s": 1})");
  WriteModel(dir / "b.pt", R"({"stage": "pursuit-straight", "wall_s": 2})");
  const Weights a = LoadWeights(dir / "a.pt", 13, 15), b = LoadWeights(dir / "b.pt", 13, 15);
  EXPECT_NE(Digest(Bytes(dir / "a.pt")), Digest(Bytes(dir / "b.pt")));
  EXPECT_EQ(WeightsDigest(a), WeightsDigest(b));
  Weights c = a;
  c.tensors[1][2] = 0.25f;
  EXPECT_NE(WeightsDigest(c), WeightsDigest(a));
  EXPECT_NE(DescribeModel(dir / "a.pt").find("weights digest " + WeightsDigest(a)), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wingman::rl
