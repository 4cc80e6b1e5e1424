#include "thor/algos/oracle_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "algos/test_oracles.h"
#include "testing/run_cli.h"
#include "thor/algos/oracle.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/rng.h"

namespace thor::algos {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

class OracleFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = thor::testing::MakeTempDir("oracle");
    path_ = dir_ + "/oracle.json";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string LoadError() const {
    try {
      LoadOracle(path_);
    } catch (const Error& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error";
    return "";
  }
  std::string dir_, path_;
};

TEST_F(OracleFileTest, RoundTripGivesTheSameValues) {
  const MlpOracle oracle = SomeOracle();
  SaveOracle(path_, oracle, "Toy-v0", 0.99, Json{{"note", "test"}});
  const std::unique_ptr<CostToGoOracle> loaded = LoadOracle(path_);
  ASSERT_EQ(loaded->obs_dim(), 2);
  Mat obs = Mat::Random(2, 50);
  IVec t(50);
  for (int j = 0; j < 50; ++j) t(j) = j % 25;
  Vec a(50), b(50);
  oracle.Values(obs, t, a);
  loaded->Values(obs, t, b);
  EXPECT_EQ(a, b);
  const OracleFile file = ReadOracleFile(path_);
  EXPECT_EQ(file.env_id, "Toy-v0");
  EXPECT_EQ(file.discount, 0.99);
  EXPECT_EQ(file.meta["note"], "test");
  EXPECT_EQ(file.oracle.horizon(), 20);
  EXPECT_TRUE(file.oracle.time_input());
}

TEST_F(OracleFileTest, TimeInputIsSavedAndVersionOneFilesUseTheStep) {
  const MlpOracle base = SomeOracle();
  const MlpOracle untimed(base.net(), base.input_mean(), base.input_std(), base.target_mean(),
                          base.target_scale(), base.horizon(), /*time_input=*/false);
  SaveOracle(path_, untimed, "Toy-v0", 0.99, Json::object());
  EXPECT_FALSE(ReadOracleFile(path_).oracle.time_input());
  // rewrites the file with `j` under a valid checksum (FNV-1a 64 of the body, as SaveOracle)
  const auto reseal = [&](Json j) {
    j.erase("checksum");
    char hex[17];
    std::snprintf(hex, sizeof(hex), "%016" PRIx64, HashName(j.dump()));
    j["checksum"] = hex;
    WriteFileAtomic(path_, j.dump());
  };
  // a version-1 file (no key) is read as the time-input oracle it was
  Json j = Json::parse(ReadFile(path_));
  j.erase("time_input");
  j["format_version"] = 1;
  reseal(j);
  EXPECT_TRUE(ReadOracleFile(path_).oracle.time_input());
  // version 2 requires the key
  j["format_version"] = 2;
  reseal(j);
  EXPECT_THAT(LoadError(), HasSubstr("missing key 'time_input'"));
}

TEST_F(OracleFileTest, TruncatedFile) {
  SaveOracle(path_, SomeOracle(), "Toy-v0", 0.99, Json::object());
  std::filesystem::resize_file(path_, std::filesystem::file_size(path_) / 2);
  EXPECT_THAT(LoadError(), AllOf(HasSubstr(path_), HasSubstr("not valid JSON")));
}

TEST_F(OracleFileTest, ModifiedParameterFailsTheChecksum) {
  SaveOracle(path_, SomeOracle(), "Toy-v0", 0.99, Json::object());
  Json j = Json::parse(ReadFile(path_));
  j["network"]["params"][3] = 0.125;
  WriteFileAtomic(path_, j.dump());
  EXPECT_THAT(LoadError(), AllOf(HasSubstr(path_), HasSubstr("checksum mismatch")));
}

TEST_F(OracleFileTest, WrongVersionMissingKeyAndMissingFile) {
  EXPECT_THAT(LoadError(), AllOf(HasSubstr(path_), HasSubstr("cannot read")));
  SaveOracle(path_, SomeOracle(), "Toy-v0", 0.99, Json::object());
  Json j = Json::parse(ReadFile(path_));
  j["format_version"] = 7;
  WriteFileAtomic(path_, j.dump());
  EXPECT_THAT(LoadError(), HasSubstr("format_version 7 is not supported"));
  j["format_version"] = 1;
  j.erase("input_std");
  WriteFileAtomic(path_, j.dump());
  EXPECT_THAT(LoadError(), HasSubstr("missing key 'input_std'"));
  WriteFileAtomic(path_, R"({"format": "thor-policy"})");
  EXPECT_THAT(LoadError(), HasSubstr("expected 'thor-oracle'"));
}

// A run loads only an oracle fitted for its task (or the task's dense twin), discount and horizon.
TEST_F(OracleFileTest, RunRefusesAnOracleOfAnotherTaskDiscountOrHorizon) {
  SaveOracle(path_, SomeOracle(), "SR-CartPole", 0.99, Json::object());
  const RunOracle oracle = RunOracle::File(path_);
  EXPECT_EQ(oracle.get()->obs_dim(), 2);
  EXPECT_NO_THROW(oracle.RequireFits("SR-CartPole", 0.99, 20));
  EXPECT_NO_THROW(oracle.RequireFits("CartPole-v1", 0.99, 20));  // its dense twin
  auto error = [&](const std::string& env, double discount, int horizon) {
    try {
      oracle.RequireFits(env, discount, horizon);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("Acrobot-v1", 0.99, 20),
              AllOf(HasSubstr(path_), HasSubstr("fitted for task 'SR-CartPole', the run is on 'Acrobot-v1'")));
  EXPECT_THAT(error("SR-CartPole", 0.995, 20),
              HasSubstr("fitted with discount 0.99, the run uses discount 0.995"));
  EXPECT_THAT(error("SR-CartPole", 0.99, 200), HasSubstr("fitted for horizon H = 20, the run has H = 200"));
}

}  // namespace
}  // namespace thor::algos
