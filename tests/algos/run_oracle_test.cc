#include "thor/algos/run_oracle.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "algos/test_oracles.h"
#include "testing/run_cli.h"
#include "thor/algos/oracle_file.h"
#include "thor/core/error.h"

namespace thor::algos {
namespace {

using ::testing::HasSubstr;

// A file is read once, with its checksum and the task it was fitted for; what a run records of it is
// its path and checksum.
TEST(RunOracleTest, AFileCarriesItsPathChecksumAndTask) {
  const std::string path = testing::MakeTempDir("thor_run_oracle_") + "/oracle.json";
  SaveOracle(path, SomeOracle(), "SR-CartPole", 0.99, Json::object());
  const RunOracle o = RunOracle::File(path);
  ASSERT_TRUE(o.has_value());
  EXPECT_TRUE(o.is_file());
  EXPECT_FALSE(o.is_object());
  EXPECT_EQ(o.file(), path);
  EXPECT_EQ(o.checksum(), ReadOracleFile(path).checksum);
  ASSERT_TRUE(o.task().has_value());
  EXPECT_EQ(o.task()->env_id, "SR-CartPole");
  EXPECT_EQ(o.task()->horizon, 20);
  EXPECT_EQ(o.Describe(), "oracle '" + path + "'");
  const Json j = o.ToJson();
  EXPECT_EQ(j["file"], path);
  EXPECT_EQ(j["checksum"], o.checksum());
  EXPECT_EQ(j["env_id"], "SR-CartPole");
  // a copy shares the network, which outlives the original
  const CostToGoOracle* values = o.get();
  RunOracle copy;
  {
    const RunOracle inner = RunOracle::File(path);
    copy = inner;
  }
  EXPECT_EQ(copy.get()->obs_dim(), values->obs_dim());
  try {
    RunOracle::File(path + ".missing");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ".missing"));
  }
}

// An object is the caller's, named by its label; its task is checked only when it states one.
TEST(RunOracleTest, AnObjectHasALabelAndMayStateItsTask) {
  const MlpOracle mlp = SomeOracle();
  const RunOracle bare = RunOracle::Object(&mlp, "hand-made");
  EXPECT_TRUE(bare.is_object());
  EXPECT_EQ(bare.get(), &mlp);
  EXPECT_EQ(bare.file(), "");
  EXPECT_EQ(bare.checksum(), "");
  EXPECT_EQ(bare.Describe(), "oracle object 'hand-made'");
  EXPECT_NO_THROW(bare.RequireFits("Acrobot-v1", 0.5, 3));  // no task stated: nothing to check
  EXPECT_EQ(bare.ToJson(), (Json{{"object", "hand-made"}}));

  const RunOracle stated = RunOracle::Object(&mlp, "fitted", OracleTask{"GoRight-v0", 0.995, 40});
  EXPECT_NO_THROW(stated.RequireFits("GoRight-v0", 0.995, 40));
  auto error = [&](const std::string& env, double discount, int horizon) {
    try {
      stated.RequireFits(env, discount, horizon);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("GoLeft-v0", 0.995, 40),
            "oracle object 'fitted': fitted for task 'GoRight-v0', the run is on 'GoLeft-v0'");
  EXPECT_THAT(error("GoRight-v0", 0.99, 40), HasSubstr("fitted with discount 0.995, the run uses discount 0.99"));
  EXPECT_THAT(error("GoRight-v0", 0.995, 41), HasSubstr("fitted for horizon H = 40, the run has H = 41"));
  EXPECT_THROW(RunOracle::Object(&mlp, ""), Error);
}

TEST(RunOracleTest, NoneIsTheDefaultAndNull) {
  const RunOracle none = nullptr;
  EXPECT_FALSE(none.has_value());
  EXPECT_FALSE(none.is_object());
  EXPECT_EQ(none.get(), nullptr);
  EXPECT_EQ(none.Describe(), "no oracle");
  EXPECT_TRUE(none.ToJson().is_null());
  EXPECT_NO_THROW(none.RequireFits("CartPole-v1", 0.99, 500));
}

}  // namespace
}  // namespace thor::algos
