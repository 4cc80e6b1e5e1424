#include "thor/exp/experiment_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "testing/run_cli.h"
#include "thor/core/file_io.h"

namespace thor::exp {
namespace {

using ::testing::HasSubstr;

Json Valid() {
  return {{"figure", "figx"}, {"env", "Acrobot-v1"}, {"horizon", 200}, {"k_values", {1, 10}},
          {"baselines", {"trpo"}}, {"batch", 1000}, {"iterations", 5}, {"seeds", 3},
          {"quick", {{"seeds", 1}, {"oracle", {{"demo_steps", 500}}}}}};
}

std::string ErrorOf(const Json& j) {
  try {
    ExperimentConfig::FromJson(j, "cfg.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ExperimentConfigTest, ValidConfigRoundTripsAndQuickOverrides) {
  const ExperimentConfig c = ExperimentConfig::FromJson(Valid(), "cfg.json");
  EXPECT_EQ(c.k_values, (std::vector<int>{1, 10}));
  EXPECT_EQ(c.EffectiveHorizon(), 200);
  const ExperimentConfig again = ExperimentConfig::FromJson(c.ToJson(), "again");
  EXPECT_EQ(again.ToJson(), c.ToJson());
  const ExperimentConfig quick = c.Quick();
  EXPECT_EQ(quick.seeds, 1);
  EXPECT_EQ(quick.oracle.demo_steps, 500);
  EXPECT_EQ(quick.oracle.expert_iterations, c.oracle.expert_iterations);  // untouched keys stay
  EXPECT_EQ(quick.iterations, 5);
}

TEST(ExperimentConfigTest, BadConfigsNameTheKey) {
  Json j = Valid();
  j["iteratoins"] = 3;
  EXPECT_THAT(ErrorOf(j), HasSubstr("unknown key 'iteratoins'"));
  j = Valid();
  j["batch"] = "big";
  EXPECT_THAT(ErrorOf(j), HasSubstr("'batch' has the wrong type"));
  j = Valid();
  j["k_values"] = {1, 0};
  EXPECT_THAT(ErrorOf(j), HasSubstr("cfg.json: key 'k_values' must be >= 1, got [1,0]"));
  j = Valid();
  j["env"] = "Pong-v5";
  EXPECT_THAT(ErrorOf(j), HasSubstr("unknown task 'Pong-v5'"));
  j = Valid();
  j["oracle"] = {{"method", "magic"}};
  EXPECT_THAT(ErrorOf(j), HasSubstr("'method'"));
  j = Valid();
  j["quick"] = {{"seeds", 0}};
  EXPECT_THAT(ErrorOf(j), HasSubstr("quick"));
  j = Valid();
  j["baselines"] = {"ppo"};
  EXPECT_THAT(ErrorOf(j), HasSubstr("'ppo'"));
  // the training settings are read by the run config's own table, at load time
  j = Valid();
  j["train"] = {{"discont", 0.99}};
  EXPECT_THAT(ErrorOf(j), HasSubstr("cfg.json: train: unknown key 'discont'"));
  j = Valid();
  j["train"] = {{"max_kl", -0.01}};
  EXPECT_THAT(ErrorOf(j), HasSubstr("cfg.json: train: key 'max_kl' must be > 0"));
  j = Valid();
  j["train"] = {{"horizon_k", 5}};
  EXPECT_THAT(ErrorOf(j), HasSubstr("cfg.json: train: key 'horizon_k' is set by the experiment itself"));
  j = Valid();
  j["quick"] = {{"train", {{"precison", "float32"}}}};
  EXPECT_THAT(ErrorOf(j), HasSubstr("cfg.json: quick: train: unknown key 'precison'"));
}

TEST(ExperimentConfigTest, RunConfigIsResolved) {
  Json j = Valid();
  j["train"] = {{"discount", 0.99}, {"precision", "float64"}};  // not the default
  const ExperimentConfig c = ExperimentConfig::FromJson(j, "cfg.json");
  const algos::PolicySearchConfig run = c.RunConfig(algos::Algo::kThor, 10, 3);
  EXPECT_EQ(run.env, "Acrobot-v1");
  EXPECT_EQ(run.horizon, 200);
  EXPECT_EQ(run.horizon_k, 10);
  EXPECT_EQ(run.seed, 3u);
  EXPECT_EQ(run.iterations, 5);
  EXPECT_EQ(run.timesteps_per_batch, 1000);
  EXPECT_EQ(run.discount, 0.99);
  EXPECT_EQ(run.precision, nn::Precision::kFloat64);
  EXPECT_EQ(c.RunConfig(algos::Algo::kTrpo, 0, 0).horizon_k, 200);
}

TEST(ExperimentConfigTest, EachConfigurationCanHaveItsOwnSettings) {
  Json j = Valid();
  j["train"] = {{"discount", 0.999}, {"critic_standardize", true}};
  j["train_by_configuration"] = {{"trpo", {{"discount", 0.995}, {"critic_standardize", false}}}};
  const ExperimentConfig c = ExperimentConfig::FromJson(j, "cfg.json");
  const algos::PolicySearchConfig trpo = c.RunConfig(algos::Algo::kTrpo, 0, 0);
  EXPECT_EQ(trpo.discount, 0.995);
  EXPECT_FALSE(trpo.critic_standardize);
  const algos::PolicySearchConfig thor = c.RunConfig(algos::Algo::kThor, 10, 0);
  EXPECT_EQ(thor.discount, 0.999);  // train's, untouched
  EXPECT_TRUE(thor.critic_standardize);
  EXPECT_EQ(ExperimentConfig::FromJson(c.ToJson(), "again").ToJson(), c.ToJson());

  j["train_by_configuration"] = {{"thor_k3", {{"discount", 0.995}}}};
  EXPECT_THAT(ErrorOf(j), HasSubstr("train_by_configuration: 'thor_k3' is not a configuration of this experiment "
                                    "(its: thor_k1, thor_k10, trpo)"));
  j["train_by_configuration"] = {{"trpo", {{"discont", 0.995}}}};
  EXPECT_THAT(ErrorOf(j), HasSubstr("cfg.json: train_by_configuration: trpo: unknown key 'discont'"));
  j["train_by_configuration"] = {{"trpo", {{"seed", 4}}}};
  EXPECT_THAT(ErrorOf(j), HasSubstr("train_by_configuration: trpo: key 'seed' is set by the experiment itself"));
  j["train_by_configuration"] = {{"trpo", 0.995}};
  EXPECT_THAT(ErrorOf(j), HasSubstr("'trpo' must be an object"));
  // a THOR configuration at another discount needs the oracle fitted at it
  j["train_by_configuration"] = {{"thor_k1", {{"discount", 0.995}}}};
  EXPECT_THAT(ErrorOf(j), HasSubstr("thor_k1 runs at discount 0.995, the oracle is fitted at train's 0.999"));
  j["oracle"] = {{"discounts", {0.995}}};
  EXPECT_THAT(ErrorOf(j), HasSubstr("0.999"));  // thor_k10 at train's discount is not listed
  j["oracle"] = {{"discounts", {0.995, 0.999}}};
  const ExperimentConfig both = ExperimentConfig::FromJson(j, "cfg.json");
  EXPECT_EQ(both.RunConfig(algos::Algo::kThor, 1, 0).discount, 0.995);
  EXPECT_EQ(both.RunConfig(algos::Algo::kThor, 10, 0).discount, 0.999);
}

TEST(ExperimentConfigTest, AnOracleFormNotStatedIsTheTasksDefault) {
  // Acrobot's reward does not depend on t: stationary, as Figures 1c and 1d chose; a sparse task,
  // whose reward comes at H: time-input, as Figure 1b chose
  EXPECT_FALSE(ExperimentConfig::FromJson(Valid(), "cfg.json").oracle.time_input);
  Json sparse = Valid();
  sparse["env"] = "SR-CartPole";
  EXPECT_TRUE(ExperimentConfig::FromJson(sparse, "cfg.json").oracle.time_input);
  Json stated = Valid();
  stated["oracle"] = {{"time_input", true}};
  EXPECT_TRUE(ExperimentConfig::FromJson(stated, "cfg.json").oracle.time_input);
  // the quick variant keeps the form
  EXPECT_FALSE(ExperimentConfig::FromJson(Valid(), "cfg.json").Quick().oracle.time_input);
}

TEST(ExperimentConfigTest, EveryShippedFigureConfigIsValid) {
  const std::string dir = std::string(THOR_SOURCE_DIR) + "/configs";
  int found = 0, pairs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    const std::string name = entry.path().stem().string();
    if (name.rfind("fig", 0) != 0) continue;
    ++found;
    const ExperimentConfig c = ExperimentConfig::Load(entry.path().string());
    EXPECT_EQ(c.figure, name);
    EXPECT_NO_THROW(c.Quick());
    // the oracle form is a per-task decision: every figure states its own rather than inherit it, and
    // the alternative under NAME-time or NAME-stationary has the other one
    const Json oracle = ReadJsonFile(entry.path().string())["oracle"];
    EXPECT_TRUE(oracle.contains("time_input")) << name;
    // so is the precision: Figure 1's float64, the arithmetic of its committed runs, whatever the
    // default; Figure 2's float32
    EXPECT_TRUE(ReadJsonFile(entry.path().string())["train"].contains("precision")) << name;
    EXPECT_EQ(c.RunConfig(algos::Algo::kThor, 10, 0).precision,
              name.rfind("fig1", 0) == 0 ? nn::Precision::kFloat64 : nn::Precision::kFloat32)
        << name;
    for (const char* form : {"-time", "-stationary"}) {
      const std::string other = dir + "/" + name + form + ".json";
      if (!std::filesystem::exists(other)) continue;
      ++pairs;
      ASSERT_TRUE(oracle.contains("time_input")) << name;
      EXPECT_EQ(ReadJsonFile(other)["oracle"].value("time_input", true), !oracle["time_input"].get<bool>()) << other;
      EXPECT_EQ(ExperimentConfig::Load(other).oracle.time_input, std::string(form) == "-time") << other;
    }
  }
  EXPECT_EQ(found, 14);  // fig1a..fig1d with their other oracle form, fig2a..fig2d, fig2a's and fig2c's other form
  EXPECT_EQ(pairs, 6);
}

TEST(ExperimentConfigTest, SweepCommandRejectsBadConfigBeforeAnyRun) {
  const std::string dir = testing::MakeTempDir("thor_badcfg_");
  Json j = Valid();
  j["k_values"] = {0};
  const std::string path = dir + "/bad.json";
  {
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(j.dump().c_str(), f);
    std::fclose(f);
  }
  testing::CliResult r = testing::RunCli("sweep " + path + " --out " + dir + "/sweep");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("bad.json: key 'k_values' must be >= 1, got [0]"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/sweep"));
  // a misspelt training key: refused before any run, naming the file and the key
  j = Valid();
  j["train"] = {{"gae_lamda", 0.9}};
  WriteFileAtomic(path, j.dump());
  r = testing::RunCli("sweep " + path + " --out " + dir + "/sweep");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(path + ": train: unknown key 'gae_lamda'"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/sweep"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace thor::exp
