#include "thor/exp/iteration_cost.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "thor/core/error.h"

namespace thor::exp {
namespace {

using ::testing::HasSubstr;

ExperimentConfig Figure() {
  const Json j = {{"figure", "figx"},       {"env", "CartPole-v1"}, {"horizon", 200},
                  {"k_values", {1, 100}},   {"baselines", {"trpo"}}, {"batch", 1000},
                  {"iterations", 10},       {"seeds", 3},
                  {"oracle", {{"expert_iterations", 4}, {"expert_batch", 2000}}}};
  return ExperimentConfig::FromJson(j, "figx.json");
}

PhaseCost Sample(double base) {
  PhaseCost p;
  p.env_s = base;
  p.network_s = 10 * base;
  p.advantage_s = 100 * base;
  p.critic_s = -base;
  p.policy_s = base * base;
  p.total_s = base + 1;
  p.cpu_s = 2 * base;
  return p;
}

// Overrides of every run config, as the CLI types --set.
ConfigOverrides<algos::PolicySearchConfig> Overrides(const Json& keys) {
  return ConfigOverrides<algos::PolicySearchConfig>::FromJson(keys, "--set");
}

TEST(IterationCostTest, MedianCostTakesEachFieldOnItsOwn) {
  // bases 1, 4, 2: every field's median is that of its own column (critic_s = -base has median -2,
  // policy_s = base^2 has median 4), not the fields of the median sample by total
  const PhaseCost m = MedianCost({Sample(1), Sample(4), Sample(2)});
  EXPECT_EQ(m.env_s, 2.0);
  EXPECT_EQ(m.network_s, 20.0);
  EXPECT_EQ(m.advantage_s, 200.0);
  EXPECT_EQ(m.critic_s, -2.0);
  EXPECT_EQ(m.policy_s, 4.0);
  EXPECT_EQ(m.total_s, 3.0);
  EXPECT_EQ(m.cpu_s, 4.0);
  const PhaseCost even = MedianCost({Sample(1), Sample(3)});
  EXPECT_EQ(even.policy_s, 5.0);  // (1 + 9) / 2
  EXPECT_TRUE(std::isnan(MedianCost({}).total_s));
}

TEST(IterationCostTest, PhasesAreScaledToTheBatch) {
  algos::IterationStats s;
  s.steps = 1250;  // whole episodes overshoot a batch of 1000 by a quarter
  s.rollout_s = 2.5;
  s.env_s = 1.25;
  s.advantage_s = 0.5;
  s.critic_s = 0.25;
  s.policy_s = 1.0;
  const PhaseCost p = PhaseCostOf(s, /*cpu_s=*/5.0, /*batch=*/1000);
  EXPECT_DOUBLE_EQ(p.env_s, 1.0);
  EXPECT_DOUBLE_EQ(p.network_s, 1.0);  // (2.5 - 1.25) * 0.8
  EXPECT_DOUBLE_EQ(p.advantage_s, 0.4);
  EXPECT_DOUBLE_EQ(p.critic_s, 0.2);
  EXPECT_DOUBLE_EQ(p.policy_s, 0.8);
  EXPECT_DOUBLE_EQ(p.total_s, 3.4);
  EXPECT_DOUBLE_EQ(p.cpu_s, 4.0);
}

TEST(IterationCostTest, ParseThreading) {
  EXPECT_EQ(ParseThreading("1x1,2x1,2x2"), (std::vector<std::pair<int, int>>{{1, 1}, {2, 1}, {2, 2}}));
  EXPECT_EQ(ParseThreading("16x4"), (std::vector<std::pair<int, int>>{{16, 4}}));
  for (const char* bad : {"", "2", "x2", "2x", "1x2", "0x0", "ax1", "1x1,", "1x1;2x2", "-1x1", "99999x1"}) {
    try {
      ParseThreading(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("threading")) << bad;
      EXPECT_THAT(e.what(), HasSubstr(Str("'", bad, "'"))) << bad;
    }
  }
}

TEST(IterationCostTest, SettingsCoverEveryPrecisionAndThreading) {
  const std::vector<CostSetting> s =
      CostSettings(Figure(), /*k=*/100, {nn::Precision::kFloat64, nn::Precision::kFloat32}, {{1, 1}, {2, 2}},
                   Overrides({{"cg_iters", 7}}));
  ASSERT_EQ(s.size(), 6u);  // 2 threadings x 2 precisions of THOR, TRPO-GAE at the first threading
  EXPECT_EQ(s[0].label, "thor-k100");
  EXPECT_TRUE(s[0].oracle);
  EXPECT_EQ(s[0].config.algo, algos::Algo::kThor);
  EXPECT_EQ(s[0].config.horizon_k, 100);
  EXPECT_EQ(s[0].config.horizon, 200);
  EXPECT_EQ(s[0].config.timesteps_per_batch, 1000);
  EXPECT_EQ(s[1].label, "trpo");
  EXPECT_FALSE(s[1].oracle);
  EXPECT_EQ(s[1].config.horizon_k, 200);
  EXPECT_EQ(s[2].config.precision, nn::Precision::kFloat32);
  EXPECT_EQ(s[3].label, "trpo");
  EXPECT_EQ(s[3].config.num_envs, 1);
  EXPECT_EQ(s[5].label, "thor-k100");
  EXPECT_EQ(s[5].config.precision, nn::Precision::kFloat32);
  EXPECT_EQ(s[5].config.num_envs, 2);
  EXPECT_EQ(s[5].num_threads, 2);
  for (const CostSetting& c : s) EXPECT_EQ(c.config.cg_iters, 7);
  EXPECT_THROW(CostSettings(Figure(), 100, {nn::Precision::kFloat64}, {{1, 2}}, {}), Error);
  EXPECT_THROW(CostSettings(Figure(), 100, {nn::Precision::kFloat64}, {{1, 1}}, Overrides({{"no_such_key", 1}})), Error);
}

TEST(IterationCostTest, CoreHoursByHand) {
  // 3 seeds x 10 iterations of 1000 steps of 2 THOR runs at 2 ms per step and 1 TRPO-GAE run at
  // 1 ms: 150 s; the expert: 4 iterations of 2000 steps at 1 ms: 8 s; steps 3 x 3 x 10 x 1000 +
  // 4 x 2000 = 98000 at 1e-4 s: 9.8 s
  const PanelCoreHours h = CorePanelHours(Figure(), 3, nn::Precision::kFloat64, /*thor_s_per_step=*/2e-3,
                                          /*trpo_s_per_step=*/1e-3, /*bare_s_per_step=*/1e-4);
  EXPECT_EQ(h.configurations, 3);
  EXPECT_DOUBLE_EQ(h.learner_steps, 90000);
  EXPECT_DOUBLE_EQ(h.expert_steps, 8000);
  EXPECT_DOUBLE_EQ(h.learner_core_h, 150.0 / 3600);
  EXPECT_DOUBLE_EQ(h.expert_core_h, 8.0 / 3600);
  EXPECT_DOUBLE_EQ(h.total_core_h, 158.0 / 3600);
  EXPECT_DOUBLE_EQ(h.bare_core_h, 9.8 / 3600);
  EXPECT_DOUBLE_EQ(h.multiple_of_bare, 158.0 / 9.8);
}

CostMeasurement Measured(const CostSetting& setting, double total_s) {
  CostMeasurement m;
  m.setting = setting;
  m.samples = {Sample(total_s - 1)};
  m.samples[0].cpu_s = total_s;
  m.steps = {1000};
  m.median = MedianCost(m.samples);
  return m;
}

// A report of figx on CartPole-v1 at batch 1000 with the measurements `settings`, for the tables.
CostReport ReportOf(std::vector<CostMeasurement> settings, double bare_s_per_step) {
  CostReport report;
  report.seeds = 3;
  report.warmup = 1;
  report.repeats = 1;
  report.configs = {Figure()};
  ExperimentCost cost;
  cost.figure = "figx";
  cost.env = "CartPole-v1";
  cost.horizon = 200;
  cost.batch = 1000;
  cost.bare_s_per_step = bare_s_per_step;
  cost.settings = std::move(settings);
  report.experiments = {cost};
  return report;
}

TEST(IterationCostTest, ReportTablesAndJson) {
  const std::vector<CostSetting> s = CostSettings(Figure(), 100, {nn::Precision::kFloat64}, {{1, 1}, {2, 2}}, {});
  ASSERT_EQ(s.size(), 3u);
  CostReport report = ReportOf({Measured(s[0], 2), Measured(s[1], 1), Measured(s[2], 1.25)}, 1e-4);
  CostMeasurement pair = Measured(s[0], 2.4);
  pair.setting.label = "thor-k100 x2";
  report.experiments[0].side_by_side = {pair};
  const std::string md = CostReportMarkdown(report);
  // THOR 1 copy: 1000 steps in 2 s, x bare = 2 / 0.1; 2 threads: 800 steps/s; 2 runs: 2000 / 2.4 = 833
  EXPECT_THAT(md, HasSubstr("| thor-k100 | float64 | 1 / 1 | 1.000 | 10.000 | 100.000 | -1.000 | 1.000 | 2.000 | "
                            "2.000 | 20.00 | 500 |"));
  EXPECT_THAT(md, HasSubstr("| thor-k100 x2 | float64 | 1 / 1 |"));
  EXPECT_THAT(md, HasSubstr("| CartPole-v1 | float64 | 500 | 800 | 833 | 833 | 2 runs |"));
  // core-hours from the CPU times: 3 seeds x 10 x (2 x 2 s + 1 x 1 s) + 4 x 1 s x 2 = 158 s = 0.0439 h
  EXPECT_THAT(md, HasSubstr("| figx | float64 | 3 x 3 | 0M | 0.0M | 0.0 | 0.0 | 0.0 | 0.0 | 16.12 |"));
  const Json j = CostReportJson(report);
  ASSERT_EQ(j["experiments"].size(), 1u);
  EXPECT_EQ(j["experiments"][0]["settings"].size(), 3u);
  EXPECT_EQ(j["experiments"][0]["settings"][0]["median"]["total_s"], 2.0);
  EXPECT_EQ(j["experiments"][0]["side_by_side"][0]["label"], "thor-k100 x2");
  ASSERT_EQ(j["core_hours"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["core_hours"][0]["total_core_h"].get<double>(), 158.0 / 3600);
}

TEST(IterationCostTest, JsonReadsBackAndMerges) {
  const ExperimentConfig config = Figure();
  const std::vector<CostSetting> s = CostSettings(config, 100, {nn::Precision::kFloat32}, {{1, 1}}, {});
  CostMeasurement m = Measured(s[0], 2);
  m.samples = {Sample(1), Sample(3)};
  m.steps = {1000, 1100};
  m.median = Sample(2);  // not what the samples give: the reader recomputes it
  CostReport report = ReportOf({m, Measured(s[1], 1)}, std::nan(""));  // not MuJoCo: written as null
  report.commit = "abc";
  report.command_line = "thor cost figx";
  report.load = "a build";
  report.repeats = 2;
  const CostReport back = CostReportFromJson(CostReportJson(report), "cost.json");
  ASSERT_EQ(back.experiments.size(), 1u);
  const ExperimentCost& b = back.experiments[0];
  EXPECT_TRUE(std::isnan(b.bare_s_per_step));
  ASSERT_EQ(b.settings.size(), 2u);
  EXPECT_EQ(b.settings[0].setting.label, "thor-k100");
  EXPECT_TRUE(b.settings[0].setting.oracle);
  EXPECT_EQ(b.settings[0].setting.config.precision, nn::Precision::kFloat32);
  EXPECT_EQ(b.settings[0].steps, (std::vector<double>{1000, 1100}));
  EXPECT_EQ(b.settings[0].median.policy_s, 5.0);  // median of 1 and 9
  EXPECT_EQ(back.configs[0].ToJson(), config.ToJson());
  EXPECT_EQ(back.load, "a build");

  CostReport other = back;
  other.commit = "def";
  other.load = "";
  other.experiments[0].figure = "figy";
  other.experiments[0].bare_s_per_step = 2e-4;
  CostReport same_figure = back;  // figx again in another window: its settings join figx's
  same_figure.experiments[0].bare_s_per_step = 3e-4;
  same_figure.experiments[0].settings.resize(1);
  const CostReport merged = MergeCostReports({back, other, same_figure});
  ASSERT_EQ(merged.experiments.size(), 2u);
  EXPECT_EQ(merged.configs.size(), 2u);
  EXPECT_EQ(merged.experiments[0].figure, "figx");
  EXPECT_EQ(merged.experiments[0].settings.size(), 3u);
  EXPECT_EQ(merged.experiments[0].bare_s_per_step, 3e-4);  // the first measured (figx's first was NaN)
  EXPECT_EQ(merged.experiments[1].figure, "figy");
  EXPECT_EQ(merged.experiments[1].settings.size(), 2u);
  EXPECT_EQ(merged.commit, "abc def");
  EXPECT_EQ(merged.command_line, "thor cost figx; thor cost figx; thor cost figx");
  EXPECT_EQ(merged.load, "a build");
  same_figure.experiments[0].batch = 2000;
  EXPECT_THROW(MergeCostReports({back, same_figure}), Error);
  other.repeats = 5;
  EXPECT_THROW(MergeCostReports({back, other}), Error);
  EXPECT_THROW(MergeCostReports({}), Error);

  // a missing key is named
  Json broken = CostReportJson(report);
  broken["experiments"][0]["settings"][1].erase("samples");
  try {
    CostReportFromJson(broken, "cost.json");
    ADD_FAILURE() << "read a setting without samples";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cost.json: experiments[0]: settings[1]: missing key 'samples'"));
  }
}

// The measurement itself on a small batch: the counts and the phases' structure, no timings.
TEST(IterationCostSmokeTest, MeasuresTheRequestedIterations) {
  const std::vector<CostSetting> s =
      CostSettings(Figure(), 100, {nn::Precision::kFloat32}, {{2, 2}}, Overrides({{"timesteps_per_batch", 300}}));
  const CostMeasurement m = MeasureCost(s[0], /*warmup=*/1, /*repeats=*/3);
  ASSERT_EQ(m.samples.size(), 3u);
  ASSERT_EQ(m.steps.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_GE(m.steps[i], 300);
    const PhaseCost& p = m.samples[i];
    EXPECT_GE(p.env_s, 0);
    EXPECT_GE(p.network_s, 0);
    EXPECT_DOUBLE_EQ(p.total_s, p.env_s + p.network_s + p.advantage_s + p.critic_s + p.policy_s);
  }
  const std::vector<CostSetting> one =
      CostSettings(Figure(), 100, {nn::Precision::kFloat64}, {{1, 1}}, Overrides({{"timesteps_per_batch", 300}}));
  const CostMeasurement pair = MeasureSideBySide(one[1], 0, 2);
  EXPECT_EQ(pair.samples.size(), 4u);  // both runs' repeats
  EXPECT_EQ(pair.setting.label, "trpo x2");
}

}  // namespace
}  // namespace thor::exp
