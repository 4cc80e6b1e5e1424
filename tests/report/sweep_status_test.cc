#include "thor/report/sweep_status.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "testing/run_cli.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"

namespace thor::report {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

struct FakeRun {
  std::string label;
  int seed;
  std::string state;  // "complete", "diverged", "partial" (a state.json and `rows` rows), "missing"
  double wall_s = 0;
  std::string commit, isa;  // "" leaves them out, as older runs did
  int rows = 20;
  std::string oracle_checksum = "";  // "" leaves it out, as runs without an oracle and older runs do
};

// A sweep of runs of 20 iterations on disk, each as `thor train` leaves it.
std::string MakeSweep(const std::vector<FakeRun>& runs) {
  const std::string dir = testing::MakeTempDir("thor_status_");
  Json plan = {{"config", {{"title", "status"}}}, {"runs", Json::array()}};
  for (const FakeRun& r : runs) {
    const std::string run_dir = Str(dir, "/runs/", r.label, "_s", r.seed);
    if (r.state != "missing") {
      MakeDirs(run_dir);
      std::string csv = "iteration,env_steps,ep_reward_mean\n";
      for (int i = 0; i < r.rows; ++i) csv += Str(i, ",", 10 * (i + 1), ",1\n");
      WriteFileAtomic(run_dir + "/progress.csv", csv);
      Json config = {{"config", {{"num_threads", r.label == "trpo" ? 2 : 1}}}, {"seed", r.seed}};
      if (!r.isa.empty()) config["vector_isa"] = r.isa;
      if (!r.oracle_checksum.empty()) config["oracle_checksum"] = r.oracle_checksum;
      WriteFileAtomic(run_dir + "/config.json", config.dump());
      if (r.state == "partial") {
        WriteFileAtomic(run_dir + "/state.json", "{}");
      } else {
        Json summary = {{"status", r.state}, {"wall_s", r.wall_s}};
        if (!r.commit.empty()) summary["commit"] = r.commit;
        WriteFileAtomic(run_dir + "/summary.json", summary.dump());
      }
    }
    Json config = {{"env", "CartPole-v1"}, {"iterations", 20}};
    if (r.label != "trpo") config["oracle"] = dir + "/oracle.json";
    plan["runs"].push_back({{"label", r.label}, {"legend", r.label == "trpo" ? "TRPO-GAE" : "THOR k=2"}, {"seed", r.seed},
                            {"dir", run_dir}, {"config", config}});
  }
  WriteFileAtomic(dir + "/sweep.json", plan.dump());
  return dir;
}

TEST(SweepStatusTest, SeedRanges) {
  EXPECT_EQ(SeedRanges({8, 0, 2, 1, 5, 7}), "0-2, 5, 7-8");
  EXPECT_EQ(SeedRanges({3}), "3");
  EXPECT_EQ(SeedRanges({}), "");
  EXPECT_EQ(RunCounts({{"b", 1}, {"a", 3}}), "a (3), b (1)");
  EXPECT_EQ(RunCounts({}), "none");
}

TEST(SweepStatusTest, CountsSeedsCommitsAndTheTimeLeftByHand) {
  const std::string a(40, 'a'), b(40, 'b');
  const std::string o(16, 'c');
  const std::string dir = MakeSweep({{"thor_k2", 0, "complete", 100, a, "avx2+fma", 20, o},
                                     {"thor_k2", 1, "complete", 100, a, "avx2+fma", 20, o},
                                     {"thor_k2", 2, "diverged", 300, b, ""},
                                     {"thor_k2", 3, "partial", 0, "", "", 5},
                                     {"trpo", 0, "complete", 200, a, "avx2+fma"},
                                     {"trpo", 1, "missing", 0, "", ""},
                                     {"trpo", 2, "missing", 0, "", ""},
                                     {"trpo", 3, "missing", 0, "", ""}});
  const SweepStatus s = ReadSweepStatus(dir);
  EXPECT_EQ(s.planned, 8);
  EXPECT_EQ(s.finished, 4);
  ASSERT_EQ(s.configurations.size(), 2u);
  const ConfigurationStatus& thor = s.configurations[0];
  EXPECT_EQ(thor.legend, "THOR k=2");
  EXPECT_THAT(thor.finished, ElementsAre(0, 1, 2));
  EXPECT_THAT(thor.diverged, ElementsAre(2));
  ASSERT_EQ(thor.partial.size(), 1u);
  EXPECT_EQ(thor.partial[0].seed, 3);
  EXPECT_EQ(thor.partial[0].iterations_done, 5);
  EXPECT_THAT(s.configurations[1].missing, ElementsAre(1, 2, 3));
  EXPECT_EQ(s.commits.at(std::string(12, 'a')), 3);
  EXPECT_EQ(s.commits.at(std::string(12, 'b')), 1);
  EXPECT_EQ(s.vector_isas.at("avx2+fma"), 3);
  EXPECT_EQ(s.vector_isas.at("unrecorded"), 1);
  // seed 2 is shaped by an oracle but, like runs before the field, does not say which; TRPO-GAE has none
  EXPECT_EQ(s.oracles, (std::map<std::string, int>{{o, 2}, {"unrecorded", 1}, {"none", 1}}));
  EXPECT_DOUBLE_EQ(s.median_wall_s, 150);  // of 100, 100, 300, 200
  EXPECT_DOUBLE_EQ(s.total_wall_s, 700);
  EXPECT_DOUBLE_EQ(s.core_s, 100 + 100 + 300 + 2 * 200);  // TRPO-GAE's run steps its copies on 2 threads
  // the partial run's 15 of 20 iterations and three whole runs, at 150 s a run
  EXPECT_DOUBLE_EQ(s.remaining_run_s, 0.75 * 150 + 3 * 150);
  const std::string text = SweepStatusText(s);
  EXPECT_THAT(text, HasSubstr("4 of 8 planned runs finished, median 2m30s a run"));
  EXPECT_THAT(text, HasSubstr("done 0-2 (diverged 2); seed 3 at iteration 5 of 20"));
  EXPECT_THAT(text, HasSubstr("not started 1-3"));
  EXPECT_THAT(text, HasSubstr("by shaping oracle (its file's checksum): cccccccccccccccc (2), none (1), unrecorded (1)"));
  EXPECT_THAT(text, HasSubstr("left: 4 runs, about 9m23s of one run at a time"));
  EXPECT_THAT(text, HasSubstr("wall time of the finished runs: 11m40s in all, 0.25 core-hours"));
  EXPECT_EQ(SweepStatusToJson(s)["remaining_run_s"], 562.5);
  EXPECT_EQ(SweepStatusToJson(s)["core_s"], 900);
}

TEST(SweepStatusTest, FindsItsRunsFromAnotherDirectoryAndSaysWhenNothingTimesTheRest) {
  // the plan names run directories relative to where the sweep ran; read from elsewhere, they are
  // found under the sweep's runs/
  const std::string dir = MakeSweep({{"trpo", 0, "missing", 0, "", ""}});
  Json plan = ReadJsonFile(dir + "/sweep.json");
  plan["runs"][0]["dir"] = "somewhere/else/runs/trpo_s0";
  plan["runs"].push_back(plan["runs"][0]);
  plan["runs"][1]["seed"] = 1;
  plan["runs"][1]["dir"] = "somewhere/else/runs/trpo_s1";
  WriteFileAtomic(dir + "/sweep.json", plan.dump());
  MakeDirs(dir + "/runs/trpo_s1");
  WriteFileAtomic(dir + "/runs/trpo_s1/summary.json", Json{{"status", "complete"}}.dump());
  const SweepStatus s = ReadSweepStatus(dir);
  EXPECT_EQ(s.finished, 1);
  EXPECT_TRUE(std::isnan(s.median_wall_s));
  EXPECT_THAT(SweepStatusText(s), HasSubstr("left: 1 runs (no finished run records its wall time)"));
}

TEST(SweepStatusTest, NotASweepIsAnErrorNamingIt) {
  const std::string dir = testing::MakeTempDir("thor_status_none_");
  try {
    ReadSweepStatus(dir);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir));
    EXPECT_THAT(e.what(), HasSubstr("holds no sweep"));
  }
}

}  // namespace
}  // namespace thor::report
