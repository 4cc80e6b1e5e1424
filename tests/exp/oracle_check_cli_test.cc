// End-to-end: `thor oracle check` on CartPole with a small oracle of each form and an untrained expert,
// the report it prints and writes, and its errors (exit status 2, the file, key or value named).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "testing/run_cli.h"
#include "thor/algos/checkpoint.h"
#include "thor/algos/oracle_file.h"
#include "thor/core/file_io.h"
#include "thor/core/json_config.h"
#include "thor/core/rng.h"

namespace thor {
namespace {

using ::testing::HasSubstr;

class OracleCheckCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("oracle_check_cli");
    // an untrained CartPole policy stands in for the expert
    nn::Policy policy(nn::PolicyKind::kCategorical, /*obs_dim=*/4, /*action_size=*/2, {8});
    Rng rng(1);
    policy.Init(rng, 0.1);
    MakeDirs(dir_ + "/expert");
    algos::SaveCheckpoint(dir_ + "/expert/policy.bin", policy, nn::ObsFilter(4),
                          Json{{"env", "CartPole-v1"}, {"horizon", 50}});
    // oracles of both forms for CartPole, H = 50
    for (bool time_input : {true, false}) {
      nn::Mlp net(/*in_dim=*/5, {6}, /*out_dim=*/1);
      net.InitGlorot(rng, 1.0);
      const algos::MlpOracle oracle(net, Vec::Zero(5), Vec::Ones(5), /*target_mean=*/10, /*target_scale=*/2,
                                    /*horizon=*/50, time_input);
      algos::SaveOracle(Oracle(time_input), oracle, "CartPole-v1", /*discount=*/0.99, Json::object());
    }
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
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
  std::string dir_;
};

TEST_F(OracleCheckCliTest, ReportsBothFormsAndWritesJson) {
  const testing::CliResult r = testing::RunCli(Base() + " --k 1,10 --bins 2 --json " + dir_ + "/check.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("time-input V^e(s, t), fitted on CartPole-v1, H = 50, gamma 0.99"));
  EXPECT_THAT(r.out, HasSubstr("uniformly random actions on CartPole-v1"));
  EXPECT_THAT(r.out, HasSubstr("[25, 50)"));
  EXPECT_THAT(r.out, HasSubstr("eps = mean|err|"));
  const Json j = ReadJsonFile(dir_ + "/check.json");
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
