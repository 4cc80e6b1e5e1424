#include "thor/report/sweep_comparison.h"
#include "thor/report/setting_grid.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "testing/run_cli.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"

namespace thor::report {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

struct RunValues {
  std::string label;  // "thor_k<k>" or "trpo"
  int seed;
  double reward;      // on every iteration, so that final = area = reward
  double wall_s;
  double kl = NAN;    // train/kl on every iteration (no such column when NaN)
};

// A sweep on disk: CartPole-v1, H = 20, float64 unless `precision` says otherwise, THOR runs with an
// oracle file whose content is `oracle_text`.
std::string MakeSide(const std::vector<RunValues>& runs, const std::string& precision = "float64",
                     const std::string& oracle_text = "{\"same\": 1}", const std::string& env = "CartPole-v1") {
  const std::string dir = testing::MakeTempDir("thor_compare_");
  WriteFileAtomic(dir + "/oracle.json", oracle_text);
  Json plan = {{"config", {{"title", "compare"}, {"env", env}}}, {"runs", Json::array()}};
  for (const RunValues& r : runs) {
    const bool thor = r.label != "trpo";
    const std::string run_dir = Str(dir, "/runs/", r.label, "_s", r.seed);
    MakeDirs(run_dir);
    const bool kl = std::isfinite(r.kl);
    std::string csv = Str("iteration,env_steps,ep_reward_mean", kl ? ",train/kl" : "", "\n");
    for (int i = 0; i < 4; ++i) csv += Str(i, ",", 10 * (i + 1), ",", r.reward, kl ? Str(",", r.kl) : "", "\n");
    WriteFileAtomic(run_dir + "/progress.csv", csv);
    WriteFileAtomic(run_dir + "/summary.json", Json{{"status", "complete"}, {"wall_s", r.wall_s}}.dump());
    Json config = {{"env", env}, {"horizon", 20}, {"seed", r.seed}, {"precision", precision},
                   {"algo", thor ? "thor" : "trpo"}};
    const int k = thor ? std::stoi(r.label.substr(std::string("thor_k").size())) : 0;
    if (thor) {
      config["horizon_k"] = k;
      config["oracle"] = dir + "/oracle.json";
    }
    plan["runs"].push_back({{"label", r.label}, {"legend", thor ? Str("THOR k=", k) : "TRPO-GAE"}, {"seed", r.seed},
                            {"dir", run_dir}, {"config", config}});
  }
  WriteFileAtomic(dir + "/sweep.json", plan.dump());
  return dir;
}

std::vector<RunValues> Runs(const std::vector<double>& thor, const std::vector<double>& trpo, double wall_s) {
  std::vector<RunValues> out;
  for (size_t s = 0; s < thor.size(); ++s) out.push_back({"thor_k2", static_cast<int>(s), thor[s], wall_s});
  for (size_t s = 0; s < trpo.size(); ++s) out.push_back({"trpo", static_cast<int>(s), trpo[s], wall_s});
  return out;
}

TEST(SweepComparisonTest, PairedTestsByHandWithHolmOverAllOfThem) {
  // THOR: differences 1, 2, 3, 4 (t = sqrt(15), 3 df); TRPO-GAE: differences 0.5, -0.5, 0.5, -0.5 (t = 0)
  const SweepSide a = LoadSweepSide(MakeSide(Runs({11, 12, 13, 14}, {5.5, 4.5, 5.5, 4.5}, 30)));
  const SweepSide b = LoadSweepSide(MakeSide(Runs({10, 10, 10, 10}, {5, 5, 5, 5}, 10), "float32"));
  EXPECT_DOUBLE_EQ(a.median_wall_s, 30);
  const SweepComparison c = CompareSweeps(a, b);
  ASSERT_EQ(c.rows.size(), 2u);
  const ComparisonRow& thor = c.rows[0];
  EXPECT_EQ(thor.legend, "THOR k=2");
  EXPECT_EQ(thor.final_test.n, 4);
  EXPECT_DOUBLE_EQ(thor.final_test.mean_difference, 2.5);
  EXPECT_DOUBLE_EQ(thor.a_auc, 12.5);
  EXPECT_DOUBLE_EQ(thor.b_auc, 10.0);
  const double u = std::sqrt(5.0);
  const double p = 1 - 2 / std::numbers::pi * (std::atan(u) + u / (1 + u * u));  // 0.0305
  EXPECT_NEAR(thor.final_test.p, p, 1e-12);
  EXPECT_NEAR(thor.auc_test.p, p, 1e-12);
  // four tests: the two at p = 0.0305 become 4 * 0.0305 = 0.122 and then max(0.122, 3 * 0.0305);
  // TRPO-GAE's two at p = 1 stay 1
  EXPECT_NEAR(thor.final_p_holm, 4 * p, 1e-12);
  EXPECT_NEAR(thor.auc_p_holm, 4 * p, 1e-12);
  EXPECT_DOUBLE_EQ(c.rows[1].final_test.p, 1.0);
  EXPECT_DOUBLE_EQ(c.rows[1].final_p_holm, 1.0);
  EXPECT_EQ(c.tests, 4);
  EXPECT_EQ(c.differing, 0);  // 0.0305 alone would be "significant"; over four tests it is not
  EXPECT_FALSE(thor.differs);
  ASSERT_EQ(c.differences.size(), 1u);
  EXPECT_EQ(c.differences[0].key, "precision");
  EXPECT_EQ(c.differences[0].a, "\"float64\"");
  EXPECT_EQ(c.differences[0].b, "\"float32\"");
  const std::string md = SweepComparisonMarkdown(c);
  EXPECT_THAT(md, HasSubstr("`precision` \"float64\" / \"float32\""));
  EXPECT_THAT(md, HasSubstr("| THOR k=2 | 4 | 12.50 | 10.00 | 2.50 ["));
  EXPECT_THAT(md, HasSubstr("A / B = 3.00"));
  EXPECT_THAT(md, HasSubstr("**Same within seed noise**"));
  const Json j = SweepComparisonToJson(c);
  EXPECT_TRUE(j["same"].get<bool>());
  EXPECT_NEAR(j["rows"][0]["final_test"]["p_holm"].get<double>(), 4 * p, 1e-12);

  // at alpha = 0.2 the THOR row differs on both measures
  const SweepComparison loose = CompareSweeps(a, b, 0.2);
  EXPECT_EQ(loose.differing, 2);
  EXPECT_TRUE(loose.rows[0].differs);
  EXPECT_FALSE(loose.rows[1].differs);
  EXPECT_THAT(loose.verdict, HasSubstr("2 of 4 paired tests differ"));
  EXPECT_THAT(loose.verdict, HasSubstr("THOR k=2 (final), THOR k=2 (area)"));
}

TEST(SweepComparisonTest, OnlySeedsFinishedInBothArePaired) {
  // B lacks seed 3 of THOR and has only one TRPO-GAE seed: THOR pairs 3 seeds, TRPO-GAE is left out
  std::vector<RunValues> b_runs = Runs({10, 10, 10}, {5}, 10);
  const SweepComparison c =
      CompareSweeps(LoadSweepSide(MakeSide(Runs({11, 13, 15, 100}, {5, 6}, 10))), LoadSweepSide(MakeSide(b_runs)));
  ASSERT_EQ(c.rows.size(), 1u);
  EXPECT_EQ(c.rows[0].final_test.n, 3);
  EXPECT_DOUBLE_EQ(c.rows[0].final_test.mean_difference, 3.0);  // 1, 3, 5: seed 3's +90 is not paired
  EXPECT_EQ(c.tests, 2);
}

TEST(SweepComparisonTest, IdenticalSweepsAreTheSameAndOraclesAreComparedByContent) {
  const std::vector<RunValues> runs = Runs({1, 2, 3}, {4, 5, 6}, 10);
  SweepComparison c = CompareSweeps(LoadSweepSide(MakeSide(runs)), LoadSweepSide(MakeSide(runs)));
  EXPECT_TRUE(c.differences.empty());  // the oracles' paths differ, their contents do not
  EXPECT_EQ(c.differing, 0);
  EXPECT_DOUBLE_EQ(c.rows[0].final_test.p, 1.0);
  EXPECT_THAT(SweepComparisonMarkdown(c), HasSubstr("settings are the same (and so are their oracles)"));

  c = CompareSweeps(LoadSweepSide(MakeSide(runs)), LoadSweepSide(MakeSide(runs, "float64", "{\"other\": 2}")));
  ASSERT_EQ(c.differences.size(), 1u);
  EXPECT_EQ(c.differences[0].key, "oracle");

  // the same oracle made again by another command: its provenance and checksum differ, not its content
  const std::string made_here = R"({"checksum": "aa", "net": [1, 2], "meta": {"command": "thor a", "commit": "1"}})";
  const std::string made_there = R"({"checksum": "bb", "net": [1, 2], "meta": {"command": "thor b", "commit": "2"}})";
  const std::string other_net = R"({"checksum": "aa", "net": [1, 3], "meta": {"command": "thor a", "commit": "1"}})";
  c = CompareSweeps(LoadSweepSide(MakeSide(runs, "float64", made_here)), LoadSweepSide(MakeSide(runs, "float64", made_there)));
  EXPECT_TRUE(c.differences.empty());
  c = CompareSweeps(LoadSweepSide(MakeSide(runs, "float64", made_here)), LoadSweepSide(MakeSide(runs, "float64", other_net)));
  ASSERT_EQ(c.differences.size(), 1u);
}

TEST(SweepComparisonTest, RefusesWhatCannotBeCompared) {
  auto message = [](const std::string& a, const std::string& b) {
    try {
      CompareSweeps(LoadSweepSide(a), LoadSweepSide(b));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string cartpole = MakeSide(Runs({1, 2}, {}, 1));
  EXPECT_THAT(message(cartpole, MakeSide(Runs({1, 2}, {}, 1), "float64", "{}", "Acrobot-v1")),
              HasSubstr("(Acrobot-v1, H = 20) are not the same task"));
  EXPECT_THAT(message(cartpole, MakeSide(Runs({1}, {}, 1))), HasSubstr("share no configuration with 2 or more seeds"));
  const std::string empty = testing::MakeTempDir("thor_compare_empty_");
  EXPECT_THAT(message(cartpole, empty), HasSubstr("holds no sweep"));
  EXPECT_THROW(CompareSweeps(LoadSweepSide(cartpole), LoadSweepSide(cartpole), 1.5), Error);
}

TEST(SweepComparisonTest, CommandWritesTheTableAndFailsClearly) {
  // differences 10, 11, 10, 11: t = 36.4 on 3 df, far below 0.05 / 2
  const std::string a = MakeSide(Runs({20, 21, 20, 21}, {}, 30));
  const std::string b = MakeSide(Runs({10, 10, 10, 10}, {}, 10), "float32");
  const std::string out = testing::MakeTempDir("thor_compare_out_") + "/parity";
  const testing::CliResult r = testing::RunCli(Str("compare-sweeps ", a, " ", b, " --out ", out, ".md"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| THOR k=2 | 4 | 20.50 | 10.00 | 10.50 ["));
  EXPECT_THAT(ReadFile(out + ".md"), HasSubstr("**Differs**"));
  EXPECT_EQ(ReadJsonFile(out + ".json")["differing"].get<int>(), 2);

  const testing::CliResult bad = testing::RunCli(Str("compare-sweeps ", a, " ", a, " --alpha 2"));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_THAT(bad.err, HasSubstr("alpha"));
  const testing::CliResult missing = testing::RunCli(Str("compare-sweeps ", a, " /nonexistent/dir"));
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_THAT(missing.err, HasSubstr("/nonexistent/dir"));
  EXPECT_THAT(r.out, Not(HasSubstr("nan")));
}

std::vector<RunValues> GridRuns(const std::vector<double>& thor, double trpo, double trpo_kl) {
  std::vector<RunValues> out = Runs(thor, {}, 10);
  for (int s = 0; s < 3; ++s) out.push_back({"trpo", s, trpo, 10, trpo_kl});
  return out;
}

TEST(SettingGridTest, EachConfigurationGetsItsBestCellThatIsNotFrozen) {
  // THOR's areas: A 1, 2, 3 (mean 2, SE 1/sqrt(3)), B 4, 5, 6 (5), C 5, 6, 7 (6): C, with B within
  // 2 SE of the difference (6 - 5 = 1 <= 2 sqrt(2/3) = 1.63). TRPO-GAE: A frozen at 0, B 1, C frozen
  // at 9: B, although C's area is larger, and no runner-up.
  const std::string a = MakeSide(GridRuns({1, 2, 3}, 0, 1e-17));
  const std::string b = MakeSide(GridRuns({4, 5, 6}, 1, 0.01), "float32");
  const std::string c = MakeSide(GridRuns({5, 6, 7}, 9, 0), "float64", "{\"other\": 2}");
  const SettingGrid g = BuildSettingGrid({LoadSweepSide(a), LoadSweepSide(b), LoadSweepSide(c)});
  EXPECT_EQ(g.env, "CartPole-v1");
  EXPECT_EQ(g.seeds, (std::vector<int>{0, 1, 2}));
  ASSERT_EQ(g.keys, (std::vector<std::string>{"precision", "oracle"}));
  EXPECT_EQ(g.values[1][0], "\"float32\"");
  EXPECT_EQ(g.values[2][0], "\"float64\"");
  // each cell names its own oracle file, the one its THOR runs were shaped with
  EXPECT_EQ(g.values[0][1], Json(a + "/oracle.json").dump());
  EXPECT_EQ(g.values[2][1], Json(c + "/oracle.json").dump());
  EXPECT_THAT(SettingGridMarkdown(g), HasSubstr("`oracle` \"" + c + "/oracle.json\""));
  ASSERT_EQ(g.rows.size(), 2u);
  const GridRow& thor = g.rows[0];
  EXPECT_DOUBLE_EQ(thor.cells[0].auc_mean, 2.0);
  EXPECT_NEAR(thor.cells[0].auc_se, 1 / std::sqrt(3.0), 1e-12);
  EXPECT_EQ(thor.chosen, 2);
  EXPECT_EQ(thor.runner_up, 1);
  EXPECT_TRUE(thor.within_noise);
  const GridRow& trpo = g.rows[1];
  EXPECT_EQ(trpo.cells[0].frozen, 3);
  EXPECT_FALSE(trpo.cells[0].eligible());
  EXPECT_EQ(trpo.cells[2].frozen, 3);  // a KL of exactly 0 is frozen too
  EXPECT_EQ(trpo.chosen, 1);
  EXPECT_EQ(trpo.runner_up, -1);
  const std::string md = SettingGridMarkdown(g);
  EXPECT_THAT(md, HasSubstr("*frozen 3/3*"));
  EXPECT_THAT(md, HasSubstr("| C (B within 2 SE) |"));
  EXPECT_THAT(md, HasSubstr("**6.000 ± 0.577**"));
  const Json j = SettingGridToJson(g);
  EXPECT_EQ(j["rows"][1]["chosen"].get<std::string>(), g.dirs[1]);
  EXPECT_EQ(j["rows"][1]["chosen_settings"]["precision"].get<std::string>(), "float32");

  // every cell frozen: nothing is chosen
  const SettingGrid frozen = BuildSettingGrid({LoadSweepSide(a), LoadSweepSide(c)});
  EXPECT_EQ(frozen.rows[1].chosen, -1);
  EXPECT_THAT(SettingGridMarkdown(frozen), HasSubstr("none: frozen in every cell with a finished run"));
  // beyond noise: A (2) against B (5), 3 > 1.63
  const SettingGrid ab = BuildSettingGrid({LoadSweepSide(a), LoadSweepSide(b)});
  EXPECT_EQ(ab.rows[0].chosen, 1);
  EXPECT_FALSE(ab.rows[0].within_noise);
  EXPECT_FALSE(ab.rows[0].tied);

  // the same areas in two cells (as when no cell learns at all): the first is taken, and said to be a tie
  const std::string d = MakeSide(GridRuns({0, 0, 0}, 1, 0.01), "float32");
  const std::string e = MakeSide(GridRuns({0, 0, 0}, 1, 0.01), "float64", "{\"other\": 2}");
  const SettingGrid tie = BuildSettingGrid({LoadSweepSide(d), LoadSweepSide(e)});
  EXPECT_EQ(tie.rows[0].chosen, 0);
  EXPECT_TRUE(tie.rows[0].tied);
  EXPECT_THAT(SettingGridMarkdown(tie), HasSubstr("| A (tied with B: the first cell of the tie) |"));
  EXPECT_TRUE(SettingGridToJson(tie)["rows"][0]["tied"].get<bool>());
}

// THOR as one method: its configurations of k > 1 averaged seed by seed, AggreVaTeD (k = 1) apart.
TEST(SettingGridTest, ThorAsOneMethodIsTheMeanOverItsTruncationsSeedBySeed) {
  auto cell = [](double k5_shift, double k10_shift, const std::string& oracle) {
    std::vector<RunValues> runs;
    for (int s = 0; s < 3; ++s) {
      runs.push_back({"thor_k1", s, 100.0, 10});
      runs.push_back({"thor_k5", s, 1.0 + s + k5_shift, 10});
      runs.push_back({"thor_k10", s, 3.0 + 2 * s + k10_shift, 10});
    }
    runs.push_back({"thor_k10", 3, 50.0, 10});  // a seed that only k = 10 finished: not in the method's mean
    return MakeSide(runs, "float64", oracle);
  };
  // A: per seed (1 + 3) / 2, (2 + 5) / 2, (3 + 7) / 2 = 2, 3.5, 5: mean 3.5, SE 0.866; B: k = 5 higher by
  // 3, k = 10 lower by 1: 3, 4.5, 6 (mean 4.5, same SE), within 2 SE of A; k = 10 alone prefers A
  const std::string a = cell(0, 0, "{\"a\": 1}");
  const std::string b = cell(3, -1, "{\"b\": 1}");
  const SettingGrid g = BuildSettingGrid({LoadSweepSide(a), LoadSweepSide(b)});
  ASSERT_EQ(g.rows.size(), 4u);
  const GridRow& method = g.rows.back();
  EXPECT_EQ(method.label, kThorMethodLabel);
  EXPECT_EQ(method.legend, "THOR as one method: the mean over k = 5, 10, seed by seed");
  EXPECT_EQ(method.cells[0].runs, 3);
  EXPECT_DOUBLE_EQ(method.cells[0].auc_mean, 3.5);
  EXPECT_NEAR(method.cells[0].auc_se, 1.5 / std::sqrt(3.0), 1e-12);
  EXPECT_DOUBLE_EQ(method.cells[1].auc_mean, 4.5);
  EXPECT_EQ(method.chosen, 1);
  EXPECT_TRUE(method.within_noise);
  const auto row = [&](const std::string& label) {
    return *std::find_if(g.rows.begin(), g.rows.end(), [&](const GridRow& r) { return r.label == label; });
  };
  EXPECT_EQ(row("thor_k10").chosen, 0);  // alone it prefers A, where the method prefers B
  EXPECT_EQ(row("thor_k1").cells[0].auc_mean, 100.0);
  EXPECT_THAT(SettingGridMarkdown(g), HasSubstr("| THOR as one method: the mean over k = 5, 10, seed by seed |"));
  EXPECT_EQ(SettingGridToJson(g)["rows"][3]["label"].get<std::string>(), kThorMethodLabel);
  // a configuration no cell has finished yet (a grid looked at while it runs) is said to be so, and the
  // method, whose seeds need every configuration, has none either
  std::vector<RunValues> partial = {{"thor_k5", 0, 1.0, 10}, {"thor_k5", 1, 2.0, 10}};
  const std::string p = MakeSide(partial, "float64", "{\"p\": 1}");
  Json plan = ReadJsonFile(p + "/sweep.json");
  Json unfinished = plan["runs"][0];
  unfinished["label"] = "thor_k10";
  unfinished["legend"] = "THOR k=10";
  unfinished["config"]["horizon_k"] = 10;
  unfinished["dir"] = p + "/runs/thor_k10_s0";  // never made: the run has not started
  plan["runs"].push_back(unfinished);
  WriteFileAtomic(p + "/sweep.json", plan.dump());
  const SettingGrid open = BuildSettingGrid({LoadSweepSide(p), LoadSweepSide(p)});
  const std::string open_md = SettingGridMarkdown(open);
  EXPECT_THAT(open_md, HasSubstr("| THOR k=10 | no finished run | no finished run | none: no cell has a finished run |"));
  EXPECT_EQ(open.rows.back().cells[0].runs, 0);
  EXPECT_THAT(open_md, Not(HasSubstr("frozen in every cell")));
  EXPECT_TRUE(SettingGridToJson(open)["rows"][1]["cells"][0]["auc_mean"].is_null());
  // one configuration of k > 1 is the method itself: no extra row
  EXPECT_EQ(BuildSettingGrid({LoadSweepSide(MakeSide(GridRuns({1, 2, 3}, 0, 0.01))),
                              LoadSweepSide(MakeSide(GridRuns({4, 5, 6}, 1, 0.01), "float32"))})
                .rows.size(),
            2u);
}

TEST(SettingGridTest, RefusesWhatIsNotAGridAndTheCommandWritesIt) {
  const std::string a = MakeSide(GridRuns({1, 2, 3}, 0, 1e-17));
  const std::string b = MakeSide(GridRuns({4, 5, 6}, 1, 0.01), "float32");
  EXPECT_THROW(BuildSettingGrid({LoadSweepSide(a)}), Error);
  try {
    BuildSettingGrid({LoadSweepSide(a), LoadSweepSide(MakeSide(GridRuns({1, 2, 3}, 0, 0.1), "float64", "{}", "Acrobot-v1"))});
    ADD_FAILURE() << "a grid over two tasks was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("is not the task of"));
  }
  const std::string out = testing::MakeTempDir("thor_grid_out_") + "/grid";
  const testing::CliResult r = testing::RunCli(Str("grid ", a, " ", b, " --out ", out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| TRPO-GAE |"));
  EXPECT_EQ(ReadJsonFile(out + ".json")["rows"][0]["chosen"].get<std::string>(), b);
  const testing::CliResult one = testing::RunCli(Str("grid ", a));
  EXPECT_NE(one.exit_code, 0);
  EXPECT_THAT(one.err, HasSubstr("at least 2 sweeps"));
}

}  // namespace
}  // namespace thor::report
