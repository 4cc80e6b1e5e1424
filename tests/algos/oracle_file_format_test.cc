// The oracle file (src/algos/oracle_file.cc): its documented layout and every refusal of a file whose
// checksum is intact but whose content is inconsistent. (Round trip, truncation, a modified parameter
// and version 1 files are tested in oracle_file_test.cc.)
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "testing/run_cli.h"
#include "thor/algos/oracle.h"
#include "thor/algos/mlp_oracle.h"
#include "thor/algos/oracle_file.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/rng.h"

namespace thor::algos {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// A one-dimensional oracle: inputs (x, t), one hidden layer of 3.
MlpOracle OneDimensionalOracle(bool time_input) {
  nn::Mlp net(/*in_dim=*/2, {3}, /*out_dim=*/1);
  Rng rng(21);
  net.InitGlorot(rng, 1.0);
  Vec mean(2), std_dev(2);
  mean << 0.25, 5.0;
  std_dev << 1.5, 3.0;
  return MlpOracle(net, mean, std_dev, /*target_mean=*/2.0, /*target_scale=*/0.5, /*horizon=*/10, time_input);
}

// FNV-1a 64 of the compact dump of `j` without "checksum", as 16 hex digits (the documented checksum).
std::string DocumentedChecksum(Json j) {
  j.erase("checksum");
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016" PRIx64, HashName(j.dump()));
  return hex;
}

class OracleFileFormatTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("thor_oracle_file_");
    path_ = dir_ + "/oracle.json";
    SaveOracle(path_, OneDimensionalOracle(/*time_input=*/false), "Toy-v1", 0.9, Json{{"k", 3}});
    saved_ = Json::parse(ReadFile(path_));
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Writes `j` with a valid checksum and returns ReadOracleFile's error ("" if it reads).
  std::string ErrorOf(Json j) const {
    j["checksum"] = DocumentedChecksum(j);
    WriteFileAtomic(path_, j.dump());
    try {
      ReadOracleFile(path_);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
  // The saved file with `key` set to `value`.
  Json With(const std::string& key, const Json& value) const {
    Json j = saved_;
    j[key] = value;
    return j;
  }

  std::string dir_, path_;
  Json saved_;
};

TEST_F(OracleFileFormatTest, LayoutIsTheDocumentedOne) {
  EXPECT_EQ(saved_["format"], "thor-oracle");
  EXPECT_EQ(saved_["format_version"], 2);
  EXPECT_EQ(saved_["env_id"], "Toy-v1");
  EXPECT_EQ(saved_["horizon"], 10);
  EXPECT_EQ(saved_["obs_dim"], 1);
  EXPECT_EQ(saved_["discount"], 0.9);
  EXPECT_EQ(saved_["input_mean"], Json::array({0.25, 5.0}));
  EXPECT_EQ(saved_["input_std"], Json::array({1.5, 3.0}));
  EXPECT_EQ(saved_["target_mean"], 2.0);
  EXPECT_EQ(saved_["target_scale"], 0.5);
  EXPECT_EQ(saved_["time_input"], false);
  EXPECT_EQ(saved_["meta"], Json({{"k", 3}}));
  EXPECT_EQ(saved_["network"]["sizes"], Json::array({2, 3, 1}));
  EXPECT_EQ(saved_.size(), 14u);
  ASSERT_TRUE(saved_["checksum"].is_string());
  EXPECT_EQ(saved_["checksum"].get<std::string>().size(), 16u);
  EXPECT_EQ(saved_["checksum"], DocumentedChecksum(saved_));
  // the file reads back as the same oracle, and LoadOracle gives its values
  EXPECT_EQ(ErrorOf(saved_), "");
  const OracleFile file = ReadOracleFile(path_);
  EXPECT_FALSE(file.oracle.time_input());
  EXPECT_EQ(file.meta["k"], 3);
  const std::unique_ptr<CostToGoOracle> loaded = LoadOracle(path_);
  Mat obs(1, 3);
  obs << -1.0, 0.0, 2.0;
  IVec t(3);
  t << 0, 4, 9;
  Vec a(3), b(3);
  OneDimensionalOracle(false).Values(obs, t, a);
  loaded->Values(obs, t, b);
  EXPECT_EQ(a, b);
}

TEST_F(OracleFileFormatTest, InconsistentContentIsRefusedNamingTheFile) {
  const std::string where = "oracle '" + path_ + "'";
  EXPECT_THAT(ErrorOf(With("extra", 1)), AllOf(HasSubstr(where), HasSubstr("extra")));
  EXPECT_THAT(ErrorOf(With("format", "thor-policy")), HasSubstr(where + ": format is 'thor-policy', expected 'thor-oracle'"));
  EXPECT_THAT(ErrorOf(With("horizon", 0)), HasSubstr(where + ": horizon must be >= 1, got 0"));
  EXPECT_THAT(ErrorOf(With("obs_dim", 0)), HasSubstr(where + ": obs_dim must be >= 1, got 0"));
  EXPECT_THAT(ErrorOf(With("input_mean", Json::array({0.25}))),
              HasSubstr(where + ": input_mean and input_std need obs_dim + 1 = 2 entries, got 1 and 2"));
  EXPECT_THAT(ErrorOf(With("input_std", Json::array({1.5, 0.0}))),
              HasSubstr(where + ": input_std entries must be > 0, got 0"));
  EXPECT_THAT(ErrorOf(With("target_scale", 0.0)), HasSubstr(where + ": target_mean must be finite and target_scale > 0"));
  // a network whose input does not match obs_dim + 1
  Json wide = With("obs_dim", 2);
  wide["input_mean"] = Json::array({0.25, 1.0, 5.0});
  wide["input_std"] = Json::array({1.5, 1.0, 3.0});
  EXPECT_THAT(ErrorOf(wide), HasSubstr(where + ": the network maps 2 -> 1, expected 3 -> 1"));
  // wrong types and shapes
  EXPECT_THAT(ErrorOf(With("horizon", "ten")), HasSubstr(where));
  Json not_object = Json::array({1, 2});
  WriteFileAtomic(path_, not_object.dump());
  try {
    ReadOracleFile(path_);
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(where + ": expected a JSON object"));
  }
}

}  // namespace
}  // namespace thor::algos
