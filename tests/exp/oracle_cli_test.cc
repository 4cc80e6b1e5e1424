// End-to-end: a checkpoint -> `thor demos` -> `thor oracle` -> LoadOracle, and the CLI's errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "testing/run_cli.h"
#include "thor/algos/checkpoint.h"
#include "thor/algos/oracle.h"
#include "thor/algos/oracle_file.h"
#include "thor/core/file_io.h"
#include "thor/data/demonstrations.h"

namespace thor {
namespace {

using ::testing::HasSubstr;

class OracleCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("oracle_cli");
    // an untrained CartPole policy stands in for the expert
    nn::Policy policy(nn::PolicyKind::kCategorical, /*obs_dim=*/4, /*action_size=*/2, {8});
    Rng rng(1);
    policy.Init(rng, 0.1);
    MakeDirs(dir_ + "/expert");
    algos::SaveCheckpoint(dir_ + "/expert/policy.bin", policy, nn::ObsFilter(4),
                          Json{{"env", "CartPole-v1"}, {"horizon", 50}});
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_;
};

TEST_F(OracleCliTest, DemosThenOracle) {
  const testing::CliResult demos = testing::RunCli("demos --expert " + dir_ + "/expert --steps 300 --out " +
                                                   dir_ + "/demos.h5 --seed 3");
  ASSERT_EQ(demos.exit_code, 0) << demos.err;
  EXPECT_THAT(demos.out, HasSubstr("CartPole-v1 H=50"));
  const data::Demonstrations d = data::LoadDemonstrations(dir_ + "/demos.h5");
  EXPECT_EQ(d.info.env_id, "CartPole-v1");
  EXPECT_EQ(d.info.horizon, 50);
  EXPECT_GE(d.total_steps(), 300);
  EXPECT_THAT(d.info.producer, HasSubstr("\"steps\":300"));

  const testing::CliResult oracle = testing::RunCli(
      "oracle --demos " + dir_ + "/demos.h5 --out " + dir_ + "/oracle.json --method td-schedule --gamma 0.99 "
      "--set max_lookahead=3 --set mc_epochs=2 --set td_epochs=1");
  ASSERT_EQ(oracle.exit_code, 0) << oracle.err;
  EXPECT_THAT(oracle.out, HasSubstr("stage mc"));
  EXPECT_THAT(oracle.out, HasSubstr("stage td1"));
  EXPECT_THAT(oracle.out, HasSubstr("held-out"));
  EXPECT_THAT(oracle.out, HasSubstr("stationary V^e(s)"));  // CartPole's reward does not depend on t
  const algos::OracleFile file = algos::ReadOracleFile(dir_ + "/oracle.json");
  EXPECT_FALSE(file.oracle.time_input());
  EXPECT_EQ(file.env_id, "CartPole-v1");
  EXPECT_EQ(file.discount, 0.99);
  EXPECT_EQ(file.oracle.horizon(), 50);
  EXPECT_EQ(algos::LoadOracle(dir_ + "/oracle.json")->obs_dim(), 4);
}

TEST_F(OracleCliTest, RecordsOnAnotherTaskWithItsOwnRewards) {
  // the expert of the dense twin recorded on the sparse task (spec §5)
  const testing::CliResult r = testing::RunCli("demos --expert " + dir_ + "/expert --env SR-CartPole --horizon 20 "
                                               "--steps 100 --out " + dir_ + "/sr.h5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const data::Demonstrations d = data::LoadDemonstrations(dir_ + "/sr.h5");
  EXPECT_EQ(d.info.env_id, "SR-CartPole");
  for (const data::Episode& ep : d.episodes)
    for (int t = 0; t < ep.length(); ++t)  // reward only on the step reaching H without failure
      EXPECT_EQ(ep.rewards(t), (t == 19 && !ep.terminations[t]) ? 1.0 : 0.0);
  // the sparse task's value depends on t: its oracle takes t unless told otherwise
  const testing::CliResult fit = testing::RunCli("oracle --demos " + dir_ + "/sr.h5 --out " + dir_ +
                                                 "/sr.json --method mc --set mc_epochs=1");
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  EXPECT_THAT(fit.out, HasSubstr("time-input V^e(s, t)"));
  EXPECT_TRUE(algos::ReadOracleFile(dir_ + "/sr.json").oracle.time_input());
  const testing::CliResult forced = testing::RunCli("oracle --demos " + dir_ + "/sr.h5 --out " + dir_ +
                                                    "/sr0.json --method mc --set mc_epochs=1 --set time_input=false");
  ASSERT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_FALSE(algos::ReadOracleFile(dir_ + "/sr0.json").oracle.time_input());
}

TEST_F(OracleCliTest, BadInputExitsWithTwo) {
  testing::CliResult r = testing::RunCli("oracle --demos " + dir_ + "/missing.h5 --out " + dir_ + "/o.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("missing.h5"));
  WriteFileAtomic(dir_ + "/junk.h5", "not hdf5");
  r = testing::RunCli("oracle --demos " + dir_ + "/junk.h5 --out " + dir_ + "/o.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("not an HDF5 file"));
  r = testing::RunCli("oracle --demos " + dir_ + "/junk.h5 --out " + dir_ + "/o.json --method td7");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("oracle fit method must be 'td-schedule', 'td0' or 'mc', got 'td7'"));
  r = testing::RunCli("demos --expert " + dir_ + "/nowhere --steps 10 --out " + dir_ + "/d.h5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("nowhere/policy.bin"));
  r = testing::RunCli("demos --expert " + dir_ + "/expert --env Acrobot-v1 --steps 10 --out " + dir_ + "/d.h5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("Acrobot-v1"));
  r = testing::RunCli("pipeline --task pong");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown task 'pong'"));
}

}  // namespace
}  // namespace thor
