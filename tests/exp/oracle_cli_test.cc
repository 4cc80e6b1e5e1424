// End-to-end: a checkpoint -> `thor demos` -> `thor oracle` -> LoadOracle, `thor oracle check` on both
// oracle forms, and the CLI's errors (exit status 2, the file, key or value named).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "testing/run_cli.h"
#include "thor/algos/checkpoint.h"
#include "thor/algos/oracle.h"
#include "thor/algos/oracle_file.h"
#include "thor/core/file_io.h"
#include "thor/core/json_config.h"
#include "thor/core/rng.h"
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
  // the expert of the dense twin recorded on the sparse task (docs/method.md §10)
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

// `thor oracle check` on CartPole with the untrained expert and a small oracle of each form (H = 50).
class OracleCheckCliTest : public OracleCliTest {
 protected:
  void SetUp() override {
    OracleCliTest::SetUp();
    Rng rng(2);
    for (bool time_input : {true, false}) {
      nn::Mlp net(/*in_dim=*/5, {6}, /*out_dim=*/1);
      net.InitGlorot(rng, 1.0);
      const algos::MlpOracle oracle(net, Vec::Zero(5), Vec::Ones(5), /*target_mean=*/10, /*target_scale=*/2,
                                    /*horizon=*/50, time_input);
      algos::SaveOracle(Oracle(time_input), oracle, "CartPole-v1", /*discount=*/0.99, Json::object());
    }
  }
  std::string Oracle(bool time_input) const { return dir_ + (time_input ? "/oracle_t.json" : "/oracle_s.json"); }
  std::string Base(bool time_input = true, int states = 20) const {
    return "oracle check --oracle " + Oracle(time_input) + " --expert " + dir_ + "/expert --rollouts 2 --episodes 5 " +
           "--states " + std::to_string(states);
  }
  void ExpectExit2(const std::string& args, const std::string& message) const {
    const testing::CliResult r = testing::RunCli(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
    EXPECT_THAT(r.err, HasSubstr(message)) << args;
  }
};

TEST_F(OracleCheckCliTest, ReportsBothFormsAndWritesJson) {
  const testing::CliResult r = testing::RunCli(Base() + " --k 1,10 --bins 2 --json " + dir_ + "/check.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("time-input V^e(s, t), fitted on CartPole-v1, H = 50, gamma 0.99"));
  EXPECT_THAT(r.out, HasSubstr("uniformly random actions on CartPole-v1"));
  EXPECT_THAT(r.out, HasSubstr("[25, 50)"));
  EXPECT_THAT(r.out, HasSubstr("eps = mean|err|"));
  EXPECT_THAT(r.out, ::testing::ContainsRegex(" s, peak resident [0-9.]+ (kB|MB)\n"));
  const Json j = ReadJsonFile(dir_ + "/check.json");
  EXPECT_GT(j["peak_resident_bytes"].get<double>(), 1e6);
  EXPECT_EQ(j["oracle_form"], "time-input");
  EXPECT_EQ(j["per_state"]["t"].size(), 20u);
  EXPECT_EQ(j["per_state"]["state"][0].size(), 4u);
  EXPECT_EQ(j["theorem2_bound"].size(), 2u);
  EXPECT_EQ(j["bins"].size(), 2u);
  EXPECT_EQ(j["config"]["horizon"], 50);

  // the same seed prints the same table; the stationary oracle says so
  const testing::CliResult again = testing::RunCli(Base() + " --k 1,10 --bins 2 --threads 2");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  auto table = [](const std::string& out) { return out.substr(out.find("error = ")); };
  EXPECT_EQ(table(again.out), table(r.out).substr(0, table(again.out).size()));
  const testing::CliResult s = testing::RunCli(Base(/*time_input=*/false));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_THAT(s.out, HasSubstr("stationary V^e(s)"));
  // default k values: 1, 10 and H = 50
  EXPECT_THAT(s.out, HasSubstr("\n      50 "));
}

TEST_F(OracleCheckCliTest, SamplesWithTheInitialOrASavedPolicy) {
  testing::CliResult r = testing::RunCli(Base() + " --policy initial --set seed=4 --set policy_hidden=[16]");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("the initial policy of CartPole-v1__trpo__kH__s4"));
  r = testing::RunCli(Base() + " --policy " + dir_ + "/expert");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("policy " + dir_ + "/expert/policy.bin"));
}

// --clip checks the oracle as runs with oracle_clip use it: CartPole's return from t lies in
// [0, (1 - 0.99^(50-t)) / 0.01], so an oracle of about -100 everywhere is 0 everywhere, and only the
// oracle's column changes.
TEST_F(OracleCheckCliTest, ClipChecksTheOracleInTheTasksReturnRange) {
  nn::Mlp net(/*in_dim=*/5, {6}, /*out_dim=*/1);
  Rng rng(3);
  net.InitGlorot(rng, 1.0);
  const std::string low = dir_ + "/oracle_low.json";
  algos::SaveOracle(low, algos::MlpOracle(net, Vec::Zero(5), Vec::Ones(5), /*target_mean=*/-100, /*target_scale=*/2,
                                          /*horizon=*/50),
                    "CartPole-v1", /*discount=*/0.99, Json::object());
  const std::string base = "oracle check --oracle " + low + " --expert " + dir_ + "/expert --rollouts 2 --episodes 5 "
                           "--states 20 --json ";
  testing::CliResult r = testing::RunCli(base + dir_ + "/as_fitted.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("clipped")));
  r = testing::RunCli(base + dir_ + "/clipped.json --clip");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("time-input V^e(s, t), clipped to the task's return range, fitted on CartPole-v1"));
  const Json fitted = ReadJsonFile(dir_ + "/as_fitted.json"), clipped = ReadJsonFile(dir_ + "/clipped.json");
  EXPECT_EQ(clipped["config"]["oracle_clip"], true);
  ASSERT_EQ(clipped["per_state"]["oracle"].size(), 20u);
  for (size_t j = 0; j < 20; ++j) {
    EXPECT_LT(fitted["per_state"]["oracle"][j].get<double>(), -50.0);
    EXPECT_EQ(clipped["per_state"]["oracle"][j].get<double>(), 0.0);
  }
  EXPECT_EQ(clipped["per_state"]["expert"], fitted["per_state"]["expert"]);
  EXPECT_DOUBLE_EQ(clipped["overall"]["bias"].get<double>(), -clipped["overall"]["expert_mean"].get<double>());
}

TEST_F(OracleCheckCliTest, BadInputExitsWithTwo) {
  ExpectExit2("oracle check --oracle " + dir_ + "/missing.json --expert " + dir_ + "/expert", "missing.json");
  ExpectExit2("oracle check --oracle " + Oracle(true) + " --expert " + dir_ + "/nothing", dir_ + "/nothing");
  ExpectExit2(Base() + " --policy " + dir_ + "/none.bin", dir_ + "/none.bin");
  ExpectExit2(Base() + " --rollouts 1", "--rollouts");
  ExpectExit2(Base(true, /*states=*/0), "--states");
  ExpectExit2(Base() + " --horizon 30", "fitted for horizon H = 50, the run has H = 30");
  ExpectExit2(Base() + " --k 1,60", "k = 60 is outside [1, H = 50]");
  ExpectExit2(Base() + " --env Acrobot-v1", "fitted for task 'CartPole-v1'");
  ExpectExit2(Base() + " --env NoSuchTask-v0", "NoSuchTask-v0");
  ExpectExit2(Base(true, /*states=*/2000), "fewer than the 2000 states");
  ExpectExit2(Base() + " --set seed=3", "describe the initial policy");
  ExpectExit2(Base() + " --policy initial --set nosuchkey=1", "nosuchkey");
  // `thor oracle` itself still wants its files
  ExpectExit2("oracle --out " + dir_ + "/o.json", "--demos is required");
}

}  // namespace
}  // namespace thor
