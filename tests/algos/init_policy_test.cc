// A warm start (RunOptions::init_policy): a fresh run starts from a checkpoint's policy and
// observation filter exactly, records the file by path and checksum, counts a run in its directory
// as its own only when that run started from the same file, and refuses a policy that does not fit
// before it makes a run directory.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "testing/run_cli.h"
#include "thor/algos/checkpoint.h"
#include "thor/algos/policy_search.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/json_config.h"

namespace thor::algos {
namespace {

using ::testing::HasSubstr;

PolicySearchConfig Small(int seed) {
  PolicySearchConfig c;
  c.env = "CartPole-v1";
  c.iterations = 3;
  c.timesteps_per_batch = 400;
  c.policy_hidden = c.critic_hidden = {16, 16};
  c.seed = seed;
  return c;
}

RunResult RunFrom(const PolicySearchConfig& c, const std::string& dir, const std::string& init_policy) {
  RunOptions options;
  options.out_dir = dir;
  options.init_policy = init_policy;
  return RunPolicySearch(c, RunOracle(), options);
}

class InitPolicyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = testing::MakeTempDir("thor_init_policy_");
    RunFrom(Small(3), root_ + "/trained", "");
    trained_ = root_ + "/trained/policy.bin";
  }
  std::string root_, trained_;
};

TEST_F(InitPolicyTest, TheSearchStartsFromTheCheckpointsPolicyAndFilterExactly) {
  const PolicyCheckpoint start = LoadCheckpoint(trained_);
  const PolicySearchConfig c = ResolveBuiltin(Small(7));
  PolicySearch search(c, BuiltinEnvFactory(c), RunOracle());
  ASSERT_NE(search.policy().GetParams(), start.policy.GetParams());  // a fresh policy is another one
  search.StartFrom(start.policy, start.filter, trained_);
  EXPECT_EQ(search.policy().GetParams(), start.policy.GetParams());
  EXPECT_EQ(search.filter().count(), start.filter.count());
  EXPECT_GT(start.filter.count(), 0);
  EXPECT_EQ(search.filter().mean(), start.filter.mean());
  EXPECT_EQ(search.filter().m2(), start.filter.m2());
}

TEST_F(InitPolicyTest, ARunRecordsItsInitialPolicyAndIsItsOwnOnlyWithTheSameFile) {
  const std::string dir = root_ + "/warm";
  const RunResult warm = RunFrom(Small(7), dir, trained_);
  EXPECT_FALSE(warm.already_finished);
  const Json record = ReadJsonFile(dir + "/config.json");
  EXPECT_EQ(record.value("init_policy", ""), trained_);
  EXPECT_EQ(record.value("init_policy_checksum", "").size(), 16u);
  // the same command again is the same run; without the initial policy it is another one
  EXPECT_TRUE(RunFrom(Small(7), dir, trained_).already_finished);
  try {
    RunFrom(Small(7), dir, "");
    FAIL() << "a finished run from another initial policy was taken as this one";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("init_policy_checksum"));
  }
  // a cold run's directory is not a warm run's either
  RunFrom(Small(7), root_ + "/cold", "");
  EXPECT_THROW(RunFrom(Small(7), root_ + "/cold", trained_), Error);
}

TEST_F(InitPolicyTest, APolicyThatDoesNotFitIsRefusedBeforeAnyRunDirectory) {
  PolicySearchConfig other = Small(7);
  other.policy_hidden = {8};
  const std::string dir = root_ + "/misfit";
  try {
    RunFrom(other, dir, trained_);
    FAIL() << "a 4-16-16-2 policy was loaded into a 4-8-2 run";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("categorical 4-16-16-2"));
    EXPECT_THAT(e.what(), HasSubstr("categorical 4-8-2"));
  }
  EXPECT_FALSE(FileExists(dir + "/config.json"));
  try {
    RunFrom(Small(7), root_ + "/missing", root_ + "/no_such_policy.bin");
    FAIL() << "a missing initial policy was not refused";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no_such_policy.bin"));
  }
  EXPECT_FALSE(FileExists(root_ + "/missing/config.json"));
}

}  // namespace
}  // namespace thor::algos
