#include "thor/report/form_decision.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "algos/test_oracles.h"
#include "testing/run_cli.h"
#include "thor/algos/oracle_file.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"

namespace thor::report {
namespace {

using ::testing::HasSubstr;

// Population std 1 over 3 runs: an SE of 1/sqrt(2) per mean, so two such groups differ with an SE of 1.
GroupSummary Group(const std::string& legend, bool thor, int k, double auc_mean, double final_mean) {
  GroupSummary g;
  g.legend = g.label = legend;
  g.thor = thor;
  g.k = k;
  g.horizon = 100;
  g.runs = 3;
  g.auc_mean = auc_mean;
  g.final_mean = final_mean;
  g.auc_std = g.final_std = 1.0;
  return g;
}

FormSweep Sweep(bool time_input, double k10_auc, double k50_auc) {
  FormSweep s;
  s.dir = time_input ? "time" : "stationary";
  s.time_input = time_input;
  s.env = "Acrobot-v1";
  s.horizon = 100;
  s.groups = {Group("AggreVaTeD", true, 1, -150, -140), Group("THOR k=10", true, 10, k10_auc, k10_auc + 5),
              Group("THOR k=50", true, 50, k50_auc, k50_auc + 5), Group("TRPO-GAE", false, 100, -120, -90)};
  return s;
}

TEST(FormDecisionTest, ASignificantAreaDifferenceDecides) {
  // k = 10: +20, k = 50: +10 for time-input: mean 15, SE sqrt(1 + 1) / 2
  const FormDecision d = DecideOracleForm(Sweep(true, -80, -90), Sweep(false, -100, -100));
  EXPECT_EQ(d.compared, 2);  // AggreVaTeD (k = 1) and TRPO-GAE are shown, not compared
  ASSERT_EQ(d.rows.size(), 4u);
  EXPECT_DOUBLE_EQ(d.rows[1].auc_difference, 20.0);
  EXPECT_DOUBLE_EQ(d.rows[1].auc_se, 1.0);
  EXPECT_DOUBLE_EQ(d.rows[3].final_difference, 0.0);
  EXPECT_DOUBLE_EQ(d.mean_auc_difference, 15.0);
  EXPECT_DOUBLE_EQ(d.mean_auc_se, std::sqrt(2.0) / 2);
  EXPECT_TRUE(d.significant);
  EXPECT_TRUE(d.chosen_time_input);
  EXPECT_EQ(d.time_larger, 2);
  EXPECT_EQ(d.stationary_larger, 0);
  EXPECT_THAT(d.reason, HasSubstr("significant, for the time-input form"));
}

TEST(FormDecisionTest, TheOrderOfTheSweepsDoesNotMatter) {
  const FormDecision a = DecideOracleForm(Sweep(true, -100, -100), Sweep(false, -60, -95));
  const FormDecision b = DecideOracleForm(Sweep(false, -60, -95), Sweep(true, -100, -100));
  EXPECT_FALSE(a.chosen_time_input);
  EXPECT_DOUBLE_EQ(a.mean_auc_difference, -22.5);
  EXPECT_EQ(FormDecisionToJson(a).dump(), FormDecisionToJson(b).dump());
  EXPECT_EQ(a.time_dir, "time");
  EXPECT_EQ(a.stationary_dir, "stationary");
}

TEST(FormDecisionTest, WithinNoiseTheOracleCheckDecidesLearnersFirst) {
  // +1 and -0.5: mean 0.25 against a 2 SE of 1.41, so not significant; the larger area is time-input's
  FormSweep time = Sweep(true, -99, -100.5), stationary = Sweep(false, -100, -100);
  FormDecision d = DecideOracleForm(time, stationary);
  EXPECT_FALSE(d.significant);
  EXPECT_TRUE(d.chosen_time_input);  // no check: the larger area
  EXPECT_THAT(d.reason, HasSubstr("no oracle check"));
  EXPECT_EQ(d.time_larger, 1);
  EXPECT_EQ(d.stationary_larger, 1);

  time.random_mean_abs_error = 24.3;
  stationary.random_mean_abs_error = 8.8;
  d = DecideOracleForm(time, stationary);
  EXPECT_FALSE(d.chosen_time_input);
  EXPECT_THAT(d.reason, HasSubstr("random policy's states 24.3 (time-input) against 8.8 (stationary)"));

  // the learners' states outrank the random policy's
  time.learner_mean_abs_error = 3;
  stationary.learner_mean_abs_error = 4;
  d = DecideOracleForm(time, stationary);
  EXPECT_TRUE(d.chosen_time_input);
  EXPECT_THAT(d.reason, HasSubstr("learners' states 3 (time-input) against 4 (stationary)"));
}

TEST(FormDecisionTest, ConfigurationsWithoutFinishedRunsOnBothSidesAreLeftOut) {
  FormSweep time = Sweep(true, -80, -90), stationary = Sweep(false, -100, -100);
  stationary.groups[2].runs = 0;  // k = 50 not run with the stationary oracle
  time.groups[3].runs = 1;        // TRPO-GAE shown with one seed
  FormDecision d = DecideOracleForm(time, stationary);
  EXPECT_EQ(d.compared, 1);
  EXPECT_EQ(d.rows.size(), 3u);
  EXPECT_DOUBLE_EQ(d.mean_auc_difference, 20.0);
  const std::string md = FormDecisionMarkdown(d);
  EXPECT_THAT(md, HasSubstr("| THOR k=10 | 3 / 3 | -80.00 ± 1.00 | -100.00 ± 1.00 | 20.00 ± 1.00 |"));
  EXPECT_THAT(md, HasSubstr("**Chosen: time-input**"));
  EXPECT_THAT(md, Not(HasSubstr("THOR k=50")));
  EXPECT_THAT(md, HasSubstr("| TRPO-GAE | 1 / 3 | -120.00 ± 1.00 | -120.00 ± 1.00 | 0.00 ± – |"));

  // one seed has no standard error: shown, not decided on
  stationary.groups[2].runs = 3;
  time.groups[1].runs = 1;
  d = DecideOracleForm(time, stationary);
  EXPECT_THAT(FormDecisionMarkdown(d), HasSubstr("| THOR k=10 | 1 / 3 | -80.00 ± 1.00 | -100.00 ± 1.00 | 20.00 ± – |"));
  EXPECT_EQ(d.compared, 1);
  EXPECT_DOUBLE_EQ(d.mean_auc_difference, 10.0);  // k = 50 alone
}

TEST(FormDecisionTest, RefusesSweepsThatCannotBeCompared) {
  auto message = [](const FormSweep& a, const FormSweep& b) {
    try {
      DecideOracleForm(a, b);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message(Sweep(true, 0, 0), Sweep(true, 0, 0)), HasSubstr("both use the time-input oracle"));
  FormSweep other = Sweep(false, 0, 0);
  other.horizon = 500;
  EXPECT_THAT(message(Sweep(true, 0, 0), other), HasSubstr("(Acrobot-v1, H = 500) are not the same task"));
  FormSweep none = Sweep(false, 0, 0);
  none.groups.resize(1);  // AggreVaTeD only
  EXPECT_THAT(message(Sweep(true, 0, 0), none), HasSubstr("share no THOR configuration with k > 1"));
  FormSweep single = Sweep(false, 0, 0);
  for (GroupSummary& g : single.groups) g.runs = 1;
  EXPECT_THAT(message(Sweep(true, 0, 0), single), HasSubstr("at least 2 finished runs in each"));
}

// A `thor reproduce` output on disk: oracle/oracle.json of the given form and a sweep of THOR k = 2
// over two seeds whose rewards are 10 * seed + offset on every iteration.
std::string MakeResults(bool time_input, double offset, bool with_check) {
  const std::string dir = testing::MakeTempDir("thor_forms_");
  MakeDirs(dir + "/oracle");
  const algos::MlpOracle base = algos::SomeOracle();
  algos::SaveOracle(dir + "/oracle/oracle.json",
                    algos::MlpOracle(base.net(), base.input_mean(), base.input_std(), base.target_mean(),
                                     base.target_scale(), base.horizon(), time_input),
                    "CartPole-v1", 0.99, Json::object());
  Json plan = {{"config", {{"title", "forms"}, {"env", "CartPole-v1"}}}, {"runs", Json::array()}};
  for (int seed = 0; seed < 2; ++seed) {
    const std::string run_dir = Str(dir, "/sweep/runs/k2_s", seed);
    MakeDirs(run_dir);
    std::string csv = "iteration,env_steps,ep_reward_mean\n";
    for (int i = 0; i < 4; ++i) csv += Str(i, ",", 10 * (i + 1), ",", 10 * seed + offset, "\n");
    WriteFileAtomic(run_dir + "/progress.csv", csv);
    WriteFileAtomic(run_dir + "/summary.json", "{\"status\": \"complete\"}");
    plan["runs"].push_back({{"label", "thor_k2"},
                            {"legend", "THOR k=2"},
                            {"seed", seed},
                            {"dir", run_dir},
                            {"config", {{"env", "CartPole-v1"}, {"algo", "thor"}, {"horizon_k", 2}, {"horizon", 20}}}});
  }
  WriteFileAtomic(dir + "/sweep/sweep.json", plan.dump());
  if (with_check) {
    const Json overall = {{"mean_abs_error", 2.5}, {"bias", -1.0}};
    WriteFileAtomic(dir + "/sweep/oracle_check.json",
                    Json{{"rows", {{{"source", "random"}, {"overall", overall}},
                                   {{"source", "thor_k2"}, {"overall", {{"mean_abs_error", 0.5}, {"bias", 0.1}}}}}}}
                        .dump());
  }
  return dir;
}

TEST(FormDecisionTest, LoadsAReproduceOutput) {
  const std::string dir = MakeResults(/*time_input=*/false, 3.0, /*with_check=*/true);
  const FormSweep s = LoadFormSweep(dir);
  EXPECT_FALSE(s.time_input);
  EXPECT_EQ(s.env, "CartPole-v1");
  EXPECT_EQ(s.horizon, 20);
  ASSERT_EQ(s.groups.size(), 1u);
  EXPECT_EQ(s.groups[0].runs, 2);
  EXPECT_DOUBLE_EQ(s.groups[0].auc_mean, 8.0);  // (3 + 13) / 2
  EXPECT_DOUBLE_EQ(s.random_mean_abs_error, 2.5);
  EXPECT_DOUBLE_EQ(s.random_bias, -1.0);
  EXPECT_DOUBLE_EQ(s.learner_mean_abs_error, 0.5);
  EXPECT_EQ(s.learners_checked, 1);

  const std::string timed = MakeResults(/*time_input=*/true, 1.0, /*with_check=*/false);
  const FormSweep t = LoadFormSweep(timed);
  EXPECT_TRUE(t.time_input);
  EXPECT_TRUE(std::isnan(t.random_mean_abs_error));
  const FormDecision d = DecideOracleForm(t, s);
  EXPECT_DOUBLE_EQ(d.mean_auc_difference, -2.0);
  EXPECT_FALSE(d.chosen_time_input);  // within noise (std 5 over 2 seeds) and only one side checked
  EXPECT_THAT(d.reason, HasSubstr("no oracle check"));
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(timed);
}

TEST(FormDecisionTest, LoadNamesWhatIsMissing) {
  const std::string dir = testing::MakeTempDir("thor_forms_empty_");
  try {
    LoadFormSweep(dir);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("no " + dir + "/oracle/oracle.json"));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace thor::report
