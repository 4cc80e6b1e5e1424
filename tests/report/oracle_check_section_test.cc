#include "thor/report/oracle_check_section.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/run_cli.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/json_config.h"

namespace thor::report {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// One row of oracle_check.json as exp::CheckOracleOnSweep writes it (one step bin).
Json CheckRow(const std::string& source, const std::string& legend, int seed) {
  Json row = {{"source", source}, {"legend", legend}, {"episode_return_mean", -80.0}, {"oracle_form", "stationary"},
              {"discount", 0.5},
              {"overall", {{"mean_abs_error", 1.5}, {"max_abs_error", 4.0}, {"bias", 0.5}, {"mean_se", 0.25}}},
              {"bins", {{{"t_begin", 0}, {"t_end", 20}, {"states", 10}, {"mean_abs_error", 1.5}, {"bias", 0.5}}}},
              {"theorem2_bound", {{{"k", 10}, {"eps_mean_abs", 7.0}}}}};
  if (seed >= 0) row["seed"] = seed;
  return row;
}

Json Identity(const std::string& commit, const std::string& finished_at) {
  return {{"commit", commit}, {"finished_at", finished_at}};
}

// A sweep of three finished runs (k = 2, k = 5, TRPO-GAE; seed 0) and an oracle check of them.
std::string MakeCheckedSweep(const Json& learner_rows, bool oracle_clip = false) {
  const std::string dir = testing::MakeTempDir("thor_sweep_check_");
  Json plan = {{"config", {{"title", "check"}}}, {"runs", Json::array()}};
  for (const char* label : {"thor_k2", "thor_k5", "trpo"}) {
    const std::string run_dir = Str(dir, "/runs/", label, "_s0");
    MakeDirs(run_dir);
    WriteFileAtomic(run_dir + "/summary.json",
                    Json{{"status", "complete"}, {"commit", std::string(40, 'a')}, {"finished_at", "2026-12-17T10:00:00Z"}}
                        .dump());
    plan["runs"].push_back({{"label", label}, {"legend", label}, {"seed", 0}, {"dir", run_dir}});
  }
  WriteFileAtomic(dir + "/sweep.json", plan.dump());
  Json rows = Json::array({CheckRow("random", "uniformly random actions", -1)});
  for (const Json& r : learner_rows) rows.push_back(r);
  Json options = {{"states", 10}, {"rollouts", 2}};
  if (oracle_clip) options["oracle_clip"] = true;
  WriteFileAtomic(dir + "/oracle_check.json",
                  Json{{"oracle", "o.json"}, {"options", options}, {"rows", rows}}.dump());
  return dir;
}

TEST(OracleCheckSectionTest, MarksRowsOfEarlierRunsAndRowsThatDoNotSayWhichRun) {
  const std::string now = std::string(40, 'a');
  Json current = CheckRow("thor_k2", "THOR k=2", 0);
  current["run"] = Identity(now, "2026-12-17T10:00:00Z");
  Json earlier = CheckRow("thor_k5", "THOR k=5", 0);
  earlier["run"] = Identity(std::string(40, 'b'), "2026-12-16T09:00:00Z");  // since run again
  const Json unrecorded = CheckRow("trpo", "TRPO-GAE", 0);
  const std::string md = OracleCheckSection(MakeCheckedSweep(Json::array({current, earlier, unrecorded})));
  EXPECT_THAT(md, HasSubstr("| THOR k=2 | 0 | -80.00 |"));
  EXPECT_THAT(md, HasSubstr("| THOR k=5 | 0 * | -80.00 |"));
  EXPECT_THAT(md, HasSubstr("| TRPO-GAE | 0 † | -80.00 |"));
  EXPECT_THAT(md, HasSubstr("| uniformly random actions | – |"));
  EXPECT_THAT(md, HasSubstr("Rows marked * were checked on an earlier run"));
  EXPECT_THAT(md, HasSubstr("THOR k=5 seed 0: checked on the run of commit bbbbbbbbbbbb finished 2026-12-16T09:00:00Z, "
                            "the sweep's is commit aaaaaaaaaaaa finished 2026-12-17T10:00:00Z"));
  EXPECT_THAT(md, Not(HasSubstr("THOR k=2 seed 0:")));
  EXPECT_THAT(md, HasSubstr("Rows marked † do not record which run they checked (the check predates that record): TRPO-GAE seed 0."));
}

TEST(OracleCheckSectionTest, StatesTheChecksTimeAndPeakMemoryFromItsCostFile) {
  Json row = CheckRow("thor_k2", "THOR k=2", 0);
  row["run"] = Identity(std::string(40, 'a'), "2026-12-17T10:00:00Z");
  const std::string dir = MakeCheckedSweep(Json::array({row}));
  // the checks written before the cost file: no sentence
  EXPECT_THAT(OracleCheckSection(dir), Not(HasSubstr("The check took")));
  WriteFileAtomic(dir + "/oracle_check_cost.json",
                  Json{{"wall_s", 65.2}, {"peak_resident_bytes", 123.4e6}, {"policies", 2}, {"env_copies", 1600},
                       {"expert_env_steps", 987654}, {"commit", "0123456789abcdef0123"}}
                      .dump());
  EXPECT_THAT(OracleCheckSection(dir),
              HasSubstr("\nThe check took 1m05s of wall time for 2 policies (1600 env copies at a time, 987654 expert "
                        "steps in all), and the process's resident set peaked at 123.4 MB during it (binary "
                        "0123456789ab).\n"));
  // a system that does not show the resident set
  WriteFileAtomic(dir + "/oracle_check_cost.json",
                  Json{{"wall_s", 5.0}, {"peak_resident_bytes", nullptr}, {"policies", 2}, {"env_copies", 16},
                       {"expert_env_steps", 10}, {"commit", "abc"}}
                      .dump());
  EXPECT_THAT(OracleCheckSection(dir), HasSubstr("peaked at an unknown size during it (binary abc)"));
}

TEST(OracleCheckSectionTest, AllRowsOfTheSweepsRunsNeedNoNote) {
  const std::string now = std::string(40, 'a');
  Json row = CheckRow("thor_k2", "THOR k=2", 0);
  row["run"] = Identity(now, "2026-12-17T10:00:00Z");
  const std::string md = OracleCheckSection(MakeCheckedSweep(Json::array({row})));
  EXPECT_THAT(md, HasSubstr("## Oracle error where the learner goes"));
  EXPECT_THAT(md, Not(HasSubstr("earlier run")));
  EXPECT_THAT(md, Not(HasSubstr("†")));
  EXPECT_THAT(md, HasSubstr("the oracle is stationary. Learners"));
  // a check of the clipped oracle says so
  EXPECT_THAT(OracleCheckSection(MakeCheckedSweep(Json::array({row}), /*oracle_clip=*/true)),
              HasSubstr("the oracle is stationary, clipped to the task's return range as the runs use it. Learners"));
}

TEST(OracleCheckSectionTest, NamesTheConfigurationsCheckedOnALaterSeedOrNotAtAll) {
  const std::string all = OracleCheckSection(MakeCheckedSweep(
      Json::array({CheckRow("thor_k2", "THOR k=2", 0), CheckRow("thor_k5", "THOR k=5", 0), CheckRow("trpo", "TRPO-GAE", 0)})));
  EXPECT_THAT(all, HasSubstr("the oracle is stationary. Learners: the final policy of each configuration's first seed. "
                             "Step bins: [0, 20)."));
  // k = 5 checked on seed 3 (its seed 0 finished elsewhere), TRPO-GAE not at all; the plan's legends are its labels
  const std::string some = OracleCheckSection(
      MakeCheckedSweep(Json::array({CheckRow("thor_k2", "THOR k=2", 0), CheckRow("thor_k5", "THOR k=5", 3)})));
  EXPECT_THAT(some, HasSubstr("Learners: the final policy of each configuration's first seed that had finished, with "
                              "its policy, on the machine that ran the check; a later seed than the sweep's first for "
                              "thor_k5 (seed 3); none for trpo, which the table leaves out. Step bins: [0, 20)."));
  EXPECT_THAT(some, Not(HasSubstr("thor_k2 (seed")));
}

// The bound takes the largest error on any learner's states (not the random policy's), with its
// bootstrap SE when the file has it, and names eps for what it is: the error against V^e.
TEST(OracleCheckSectionTest, TheBoundTakesTheLargestErrorOnTheLearnersStates) {
  Json small = CheckRow("thor_k2", "THOR k=2", 0), large = CheckRow("thor_k5", "THOR k=5", 0);
  large["overall"]["max_abs_error"] = 9.0;
  large["overall"]["max_abs_error_se"] = 1.5;
  large["overall"]["mean_abs_error_se"] = 0.5;
  large["overall"]["max_abs_error_beyond_noise"] = 8.5;
  const std::string md = OracleCheckSection(MakeCheckedSweep(Json::array({small, large})));
  // 2 gamma^k eps / (1 - gamma^k) at gamma 0.5, k = 10: 2 * 9 / 1023
  EXPECT_THAT(md, HasSubstr("with eps = 9 ± 1.5 (bootstrap SE), the largest abs error on the learners' states "
                            "(THOR k=5 seed 0); 8.5 of it lies beyond 2 SE of its state's Monte-Carlo value."));
  EXPECT_THAT(md, HasSubstr("not against V*"));
  EXPECT_THAT(md, HasSubstr(Str("k = 10: ", FormatShort(2 * 9.0 / 1023, 3), ".")));
  EXPECT_THAT(md, HasSubstr("| THOR k=5 | 0 † | -80.00 | 1.5 ± 0.5 | 9 ± 1.5 |"));
  EXPECT_THAT(md, HasSubstr("| THOR k=2 | 0 † | -80.00 | 1.5 | 4 |"));  // a file without the SEs
}

}  // namespace
}  // namespace thor::report
