// End to end through the CLI: `thor reproduce` on a tiny config runs expert, demonstrations, oracle,
// sweep, plot and report; a second call reuses every artifact and leaves the results unchanged.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "testing/run_cli.h"
#include "thor/algos/oracle_file.h"
#include "thor/algos/oracle_fit.h"
#include "thor/algos/policy_search.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/json_config.h"

namespace thor::exp {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// An SR-CartPole experiment that runs in seconds: AggreVaTeD, THOR k = 5 and TRPO-GAE, 2 seeds.
Json TinyConfig() {
  return {{"figure", "tiny"},
          {"title", "tiny SR-CartPole"},
          {"env", "SR-CartPole"},
          {"horizon", 50},
          {"k_values", {1, 5}},
          {"baselines", {"trpo"}},
          {"batch", 300},
          {"iterations", 3},
          {"seeds", 2},
          {"train", {{"policy_hidden", {8}}, {"critic_hidden", {8}}}},
          {"oracle", {{"expert_iterations", 2}, {"expert_batch", 300}, {"demo_steps", 300}}}};
}

// --oracle-only makes the expert, its demonstrations and the oracle, and no sweep; the whole chain
// after it reuses all three.
TEST(ReproduceCliTest, OracleOnlyStopsBeforeTheSweep) {
  const std::string dir = testing::MakeTempDir("thor_repro_oracle_");
  Json config = TinyConfig();
  config["oracle"]["expert_until_plateau"] = true;  // 2 iterations: the cap comes first
  WriteFileAtomic(dir + "/tiny.json", config.dump());
  const testing::CliResult r = testing::RunCli("reproduce " + dir + "/tiny.json --oracle-only --out " + dir + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("expert: NOT plateaued at its cap of iterations (too short: 2 iterations"));
  EXPECT_THAT(r.out, HasSubstr("oracle: " + dir + "/out/oracle/oracle.json"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/oracle/oracle.json"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/oracle/demos.h5"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/sweep"));
  EXPECT_TRUE(ReadJsonFile(dir + "/out/oracle/expert.stamp.json").contains("until_plateau"));
  const testing::CliResult whole = testing::RunCli("reproduce " + dir + "/tiny.json --out " + dir + "/out --jobs 2");
  ASSERT_EQ(whole.exit_code, 0) << whole.out << whole.err;
  EXPECT_THAT(whole.out, HasSubstr("reusing oracle"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/sweep/report.md"));
  std::filesystem::remove_all(dir);
}

TEST(ReproduceCliTest, WholeChainOnATinyConfigThenResumesWithNothingToDo) {
  const std::string dir = testing::MakeTempDir("thor_repro_");
  WriteFileAtomic(dir + "/tiny.json", TinyConfig().dump());
  const testing::CliResult first = testing::RunCli("reproduce " + dir + "/tiny.json --out " + dir + "/out --jobs 2");
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err;
  EXPECT_THAT(first.out, HasSubstr("6 runs (2 seeds)"));
  EXPECT_THAT(first.out, HasSubstr("0 runs kept, 6 finished now, 0 failed"));
  const std::string sweep = dir + "/out/sweep";
  EXPECT_TRUE(std::filesystem::exists(sweep + "/figure.png"));
  EXPECT_TRUE(std::filesystem::exists(sweep + "/figure.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/oracle/demos.h5"));
  const std::string report = ReadFile(sweep + "/report.md");
  EXPECT_THAT(report, HasSubstr("AggreVaTeD (THOR k=1) | 2 |"));
  EXPECT_THAT(report, HasSubstr("TRPO-GAE | 2 |"));
  EXPECT_THAT(report, HasSubstr("held-out rmse"));
  EXPECT_THAT(report, HasSubstr("| time input | true |"));
  EXPECT_THAT(report, HasSubstr("Sparse-reward task"));
  EXPECT_THAT(report, HasSubstr("## Claims"));
  EXPECT_THAT(report, HasSubstr("## Shaped reward near the time limit"));
  EXPECT_THAT(report, HasSubstr("## Provenance\n\n6 of 6 planned runs finished. By commit: "));
  EXPECT_THAT(report, HasSubstr(" core-hours (each run's wall time times its worker threads"));
  EXPECT_THAT(report, HasSubstr("The oracle's expert: "));
  // which oracle shaped the runs: the four THOR runs record the oracle's checksum, TRPO-GAE none
  const std::string checksum = algos::ReadOracleFile(dir + "/out/oracle/oracle.json").checksum;
  EXPECT_THAT(report, HasSubstr(Str("none: no oracle): ", checksum, " (4), none (2).")));
  EXPECT_THAT(report, HasSubstr(Str("The oracle in oracle/oracle.json has checksum ", checksum,
                                    "; 4 of the 4 runs shaped by an oracle record it.")));
  // the oracle's error on the random policy's states and on each configuration's learner
  EXPECT_THAT(report, HasSubstr("## Oracle error where the learner goes"));
  const Json check = ReadJsonFile(sweep + "/oracle_check.json");
  ASSERT_EQ(check["rows"].size(), 1 + 3u);  // random, then the learners of k = 1, k = 5 and TRPO-GAE
  EXPECT_EQ(check["rows"][0]["source"], "random");
  EXPECT_EQ(check["rows"][3]["source"], "trpo");
  EXPECT_EQ(check["rows"][1]["oracle_form"], "time-input");
  EXPECT_FALSE(check["rows"][1].contains("per_state"));
  // what the check cost sits beside it, so that oracle_check.json stays the same from one check to the next
  EXPECT_FALSE(check["rows"][1].contains("wall_s"));
  EXPECT_FALSE(check["rows"][1].contains("peak_resident_bytes"));
  const Json cost = ReadJsonFile(sweep + "/oracle_check_cost.json");
  EXPECT_EQ(cost["policies"], 4);
  EXPECT_GT(cost["wall_s"].get<double>(), 0.0);
  EXPECT_GT(cost["peak_resident_bytes"].get<double>(), 1e6);
  EXPECT_GT(cost["expert_env_steps"].get<long long>(), 0);
  EXPECT_THAT(report, HasSubstr("The check took "));
  EXPECT_THAT(report, HasSubstr(" of wall time for 4 policies ("));
  EXPECT_THAT(first.out, HasSubstr("oracle check: 4 policies in "));
  EXPECT_THAT(report, Not(HasSubstr("earlier run of that configuration")));
  // every THOR run was given the oracle, the baseline was not
  const Json plan = ReadJsonFile(sweep + "/sweep.json");
  // each learner's row says which run it checked, so that a report can tell when the run changed since
  EXPECT_FALSE(check["rows"][0].contains("run"));
  for (const Json& run : plan["runs"]) {
    if (run["label"] == "trpo" && run["seed"] == 0) {
      EXPECT_EQ(check["rows"][3]["run"]["finished_at"],
                ReadJsonFile(run["dir"].get<std::string>() + "/summary.json")["finished_at"]);
    }
  }
  for (const Json& run : plan["runs"]) {
    const Json recorded = ReadJsonFile(run["dir"].get<std::string>() + "/config.json")["config"];
    EXPECT_EQ(recorded["oracle"].get<std::string>().empty(), run["label"] == "trpo") << run["dir"];
    EXPECT_EQ(recorded["horizon"], 50);
  }
  // every run's numbers, to hold against those after the calls that must change none
  auto progress_of_runs = [&] {
    std::vector<std::string> progress;
    for (const Json& run : plan["runs"]) progress.push_back(ReadFile(run["dir"].get<std::string>() + "/progress.csv"));
    return progress;
  };
  const std::vector<std::string> before = progress_of_runs();
  const testing::CliResult status = testing::RunCli("status " + dir + "/out");
  ASSERT_EQ(status.exit_code, 0) << status.err;
  EXPECT_THAT(status.out, HasSubstr("6 of 6 planned runs finished"));
  EXPECT_THAT(status.out, ::testing::ContainsRegex("AggreVaTeD \\(THOR k=1\\) +2 / 2 +done 0-1\n"));

  const testing::CliResult second = testing::RunCli("reproduce " + dir + "/tiny.json --out " + dir + "/out --jobs 2");
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_THAT(second.out, HasSubstr("reusing oracle"));
  EXPECT_THAT(second.out, Not(HasSubstr("expert")));  // a current oracle needs no expert
  EXPECT_THAT(second.out, HasSubstr("6 runs kept, 0 finished now"));
  // as in a results directory from the repository: no checkpoints, no demonstrations
  std::filesystem::remove(dir + "/out/oracle/expert/policy.bin");
  std::filesystem::remove(dir + "/out/oracle/demos.h5");
  for (const Json& run : plan["runs"]) std::filesystem::remove(run["dir"].get<std::string>() + "/policy.bin");
  const std::string oracle_before = ReadFile(dir + "/out/oracle/oracle.json");
  const testing::CliResult third = testing::RunCli("reproduce " + dir + "/tiny.json --out " + dir + "/out --jobs 2");
  ASSERT_EQ(third.exit_code, 0) << third.err;
  EXPECT_THAT(third.out, HasSubstr("reusing oracle"));
  EXPECT_THAT(third.out, HasSubstr("6 runs kept, 0 finished now"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/oracle/demos.h5"));
  EXPECT_THAT(third.out, HasSubstr("oracle check: skipped"));  // no expert policy: the committed check stays
  EXPECT_EQ(ReadJsonFile(sweep + "/oracle_check.json"), check);
  EXPECT_EQ(ReadFile(dir + "/out/oracle/oracle.json"), oracle_before);
  EXPECT_EQ(progress_of_runs(), before);
  // a run that records another oracle than the one the output holds is named as such
  for (const Json& run : plan["runs"]) {
    if (run["label"] == "trpo") continue;
    const std::string path = run["dir"].get<std::string>() + "/config.json";
    Json recorded = ReadJsonFile(path);
    recorded["oracle_checksum"] = "0123456789abcdef";
    WriteFileAtomic(path, recorded.dump());
    break;
  }
  const testing::CliResult report_again = testing::RunCli("report " + sweep);
  ASSERT_EQ(report_again.exit_code, 0) << report_again.err;
  EXPECT_THAT(ReadFile(sweep + "/report.md"),
              HasSubstr("; 3 of the 4 runs shaped by an oracle record it, and 1 records another oracle's: not shaped by "
                        "this one."));
  std::filesystem::remove_all(dir);
}

// The record of a flat expert: the same reward on every one of `iterations` iterations.
void FlattenExpertRecord(const std::string& expert_dir, int iterations) {
  std::string flat = "iteration,env_steps,ep_reward_mean\n";
  for (int i = 0; i < iterations; ++i) flat += Str(i, ",", 100 * (i + 1), ",-30\n");
  WriteFileAtomic(expert_dir + "/progress.csv", flat);
}

// A one-iteration CartPole experiment with a 3-iteration expert trying `attempts` seeds, written to
// <dir>/<name>.json; returns the `thor reproduce` command that runs it into <dir>/out.
std::string TinyExpertExperiment(const std::string& dir, const std::string& name, int attempts) {
  const Json config = {{"figure", name}, {"title", name + " expert"}, {"env", "CartPole-v1"}, {"horizon", 30},
                       {"k_values", {5}}, {"baselines", Json::array()}, {"batch", 100}, {"iterations", 1},
                       {"seeds", 1}, {"train", {{"policy_hidden", {4}}, {"critic_hidden", {4}}}},
                       {"oracle", {{"expert_iterations", 3}, {"expert_batch", 100}, {"demo_steps", 60}, {"expert_attempts", attempts}}}};
  WriteFileAtomic(dir + "/" + name + ".json", config.dump());
  return "reproduce " + dir + "/" + name + ".json --out " + dir + "/out";
}

// oracle.discounts fits one oracle per discount from the one demonstrations file, each named by its
// discount, and the THOR runs take the one of their own discount; the demonstrations hold coverage
// episodes that start at later step indices. A list without the runs' discount is refused.
TEST(ReproduceCliTest, OneOraclePerDiscountFromTheSameDemonstrationsWithCoverage) {
  const std::string dir = testing::MakeTempDir("thor_repro_discounts_");
  Json config = TinyConfig();
  config["k_values"] = {5};
  config["baselines"] = Json::array();
  config["seeds"] = 1;
  config["oracle"]["discounts"] = {0.99, 0.995};  // the runs' is the default 0.995
  config["oracle"]["coverage"] = {{"fraction", 0.5}, {"epsilon", 0.5}};
  WriteFileAtomic(dir + "/tiny.json", config.dump());
  const testing::CliResult r = testing::RunCli("reproduce " + dir + "/tiny.json --out " + dir + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("demos: coverage: "));
  const std::string oracle_dir = dir + "/out/oracle";
  EXPECT_FALSE(std::filesystem::exists(oracle_dir + "/oracle.json"));
  for (const double g : {0.99, 0.995}) {
    const std::string file = oracle_dir + "/oracle_gamma" + FormatShort(g, 6) + ".json";
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    const algos::OracleFile oracle = algos::ReadOracleFile(file);
    EXPECT_EQ(oracle.discount, g);
    EXPECT_EQ(oracle.meta["demonstrations"], oracle_dir + "/demos.h5");
  }
  const Json plan = ReadJsonFile(dir + "/out/sweep/sweep.json");
  ASSERT_EQ(plan["runs"].size(), 1u);
  EXPECT_EQ(plan["runs"][0]["config"]["oracle"], oracle_dir + "/oracle_gamma0.995.json");
  EXPECT_TRUE(ReadJsonFile(oracle_dir + "/demos.stamp.json")["demos"].contains("coverage"));
  EXPECT_THAT(ReadFile(dir + "/out/sweep/report.md"), HasSubstr("The oracle in oracle/oracle_gamma0.995.json has checksum"));
  // a second call reuses both
  const testing::CliResult again = testing::RunCli("reproduce " + dir + "/tiny.json --out " + dir + "/out");
  ASSERT_EQ(again.exit_code, 0) << again.out << again.err;
  EXPECT_THAT(again.out, HasSubstr("reusing oracle " + oracle_dir + "/oracle_gamma0.99.json"));
  EXPECT_THAT(again.out, Not(HasSubstr("oracle: wrote")));

  config["oracle"]["discounts"] = {0.99};
  WriteFileAtomic(dir + "/other.json", config.dump());
  const testing::CliResult refused = testing::RunCli("reproduce " + dir + "/other.json --out " + dir + "/other");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, HasSubstr("the THOR runs use discount 0.995, and no oracle is fitted at it"));
  std::filesystem::remove_all(dir);
}

// A config that clips its oracle (train key oracle_clip) runs with it, and its report's oracle check
// checks the clipped oracle.
TEST(ReproduceCliTest, AnOracleClipOfTheConfigReachesTheRunsAndTheCheck) {
  const std::string dir = testing::MakeTempDir("thor_repro_clip_");
  Json config = TinyConfig();
  config["k_values"] = {5};
  config["baselines"] = Json::array();
  config["seeds"] = 1;
  config["train"]["oracle_clip"] = true;
  WriteFileAtomic(dir + "/tiny.json", config.dump());
  const testing::CliResult r = testing::RunCli("reproduce " + dir + "/tiny.json --out " + dir + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::string sweep = dir + "/out/sweep";
  const Json plan = ReadJsonFile(sweep + "/sweep.json");
  ASSERT_EQ(plan["runs"].size(), 1u);
  EXPECT_EQ(ReadJsonFile(plan["runs"][0]["dir"].get<std::string>() + "/config.json")["config"]["oracle_clip"], true);
  EXPECT_EQ(ReadJsonFile(sweep + "/oracle_check.json")["options"]["oracle_clip"], true);
  EXPECT_THAT(ReadFile(sweep + "/report.md"), HasSubstr("clipped to the task's return range as the runs use it"));
  std::filesystem::remove_all(dir);
}

TEST(ReproduceCliTest, AnExpertThatNeverLearnedIsRefusedWhetherNewOrReused) {
  const std::string dir = testing::MakeTempDir("thor_repro_expert_");
  const std::string command = TinyExpertExperiment(dir, "flat", /*attempts=*/1);
  const testing::CliResult first = testing::RunCli(command);
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err;

  // the expert's record as Figure 1a's first MountainCar expert had it: the same reward on every iteration
  const std::string progress = dir + "/out/oracle/expert/progress.csv";
  const std::string original = ReadFile(progress);
  FlattenExpertRecord(dir + "/out/oracle/expert", 3);
  const testing::CliResult reused = testing::RunCli(command);  // the oracle's stamp matches: reuse path
  EXPECT_NE(reused.exit_code, 0);
  EXPECT_THAT(reused.err, HasSubstr("never learned: its ep_reward_mean is -30 on all 3 iterations"));
  EXPECT_THAT(reused.err, HasSubstr("oracle.expert_seed"));
  EXPECT_THAT(reused.err, HasSubstr("oracle.expert_attempts"));
  std::filesystem::remove(dir + "/out/oracle/oracle.json");  // the expert is reused, the oracle fitted anew
  const testing::CliResult refit = testing::RunCli(command);
  EXPECT_NE(refit.exit_code, 0);
  EXPECT_THAT(refit.err, HasSubstr("never learned"));
  EXPECT_FALSE(FileExists(dir + "/out/oracle/oracle.json"));

  WriteFileAtomic(progress, original);  // a learning expert passes
  const testing::CliResult fine = testing::RunCli(command);
  EXPECT_EQ(fine.exit_code, 0) << fine.err;
  std::filesystem::remove_all(dir);
}

TEST(ReproduceCliTest, AnExpertThatNeverLearnedIsSetAsideAndTheNextSeedTrained) {
  const std::string dir = testing::MakeTempDir("thor_repro_retry_");
  const std::string command = TinyExpertExperiment(dir, "retry", /*attempts=*/2);
  const std::string oracle_dir = dir + "/out/oracle";
  ASSERT_EQ(testing::RunCli(command).exit_code, 0);
  EXPECT_EQ(ReadJsonFile(oracle_dir + "/expert/config.json")["seed"], 0);

  // seed 0's expert as MountainCar's first one was: set aside, seed 1 trained, the oracle fitted anew
  FlattenExpertRecord(oracle_dir + "/expert", 3);
  const std::string flat = ReadFile(oracle_dir + "/expert/progress.csv");
  const testing::CliResult retried = testing::RunCli(command);
  ASSERT_EQ(retried.exit_code, 0) << retried.out << retried.err;
  EXPECT_THAT(retried.out, HasSubstr("the expert of seed 0 never learned (its ep_reward_mean is -30 on all 3 iterations"));
  EXPECT_THAT(retried.out, HasSubstr("trying seed 1"));
  EXPECT_EQ(ReadJsonFile(oracle_dir + "/expert/config.json")["seed"], 1);
  EXPECT_EQ(ReadFile(oracle_dir + "/expert-seed0-unlearned/progress.csv"), flat);
  const Json unlearned = ReadJsonFile(oracle_dir + "/unlearned_experts.json");
  ASSERT_EQ(unlearned.size(), 1u);
  EXPECT_EQ(unlearned[0]["seed"], 0);
  EXPECT_EQ(ReadJsonFile(oracle_dir + "/oracle.stamp.json")["demos"]["expert"]["seed"], 1);
  const std::string oracle = ReadFile(oracle_dir + "/oracle.json");

  // resumed, nothing to do: seed 0 is not tried again, seed 1's oracle is reused
  const testing::CliResult again = testing::RunCli(command);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_THAT(again.out, HasSubstr("reusing oracle"));
  EXPECT_THAT(again.out, Not(HasSubstr("expert:")));
  EXPECT_EQ(ReadFile(oracle_dir + "/oracle.json"), oracle);

  // the last attempt flat too: refused, naming the record of the ones before it
  FlattenExpertRecord(oracle_dir + "/expert", 3);
  const testing::CliResult refused = testing::RunCli(command);
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_THAT(refused.err, HasSubstr("never learned"));
  EXPECT_THAT(refused.err, HasSubstr("unlearned_experts.json"));
  std::filesystem::remove_all(dir);
}

// Drops from `stamp` (at `path`, a JSON pointer) every key whose value is today's default: the stamp an
// older binary, which had not those keys yet, would have written.
void DropDefaultKeys(Json* stamp, const std::string& path, const Json& defaults) {
  Json& j = (*stamp)[Json::json_pointer(path)];
  for (auto it = defaults.begin(); it != defaults.end(); ++it)
    if (j.contains(it.key()) && j[it.key()] == it.value()) j.erase(it.key());
}

// A committed figure's stamps predate config keys added since, at their defaults (Figure 2a's lack
// oracle_clip): the oracle is reused all the same, not made again; a changed value still remakes it.
TEST(ReproduceCliTest, StampsOfAnOlderBinaryAreReadWithTodaysDefaults) {
  const std::string dir = testing::MakeTempDir("thor_repro_stamps_");
  const std::string command = TinyExpertExperiment(dir, "stamps", /*attempts=*/1);
  ASSERT_EQ(testing::RunCli(command).exit_code, 0);
  const std::string oracle_dir = dir + "/out/oracle";
  const std::string oracle = ReadFile(oracle_dir + "/oracle.json");
  // the expert in its run file's form, the oracle's (empty) file beside its config, as committed
  // stamps hold it: they match exactly, and binaries before the form read today's
  EXPECT_EQ(ReadJsonFile(oracle_dir + "/expert.stamp.json")["oracle"], "");
  EXPECT_EQ(ReadJsonFile(oracle_dir + "/oracle.stamp.json")["demos"]["expert"]["oracle"], "");
  const Json policy_defaults = algos::PolicySearchConfig().ToJson();
  const Json fit_defaults = algos::OracleFitConfig().ToJson();
  Json oracle_stamp = ReadJsonFile(oracle_dir + "/oracle.stamp.json");
  const size_t keys_before = oracle_stamp["demos"]["expert"].size() + oracle_stamp["fit"].size();
  DropDefaultKeys(&oracle_stamp, "/demos/expert", policy_defaults);
  DropDefaultKeys(&oracle_stamp, "/fit", fit_defaults);
  ASSERT_LT(oracle_stamp["demos"]["expert"].size() + oracle_stamp["fit"].size() + 10, keys_before);
  ASSERT_FALSE(oracle_stamp["demos"]["expert"].contains("oracle_clip"));
  WriteFileAtomic(oracle_dir + "/oracle.stamp.json", oracle_stamp.dump(1));
  Json expert_stamp = ReadJsonFile(oracle_dir + "/expert.stamp.json");
  DropDefaultKeys(&expert_stamp, "", policy_defaults);
  WriteFileAtomic(oracle_dir + "/expert.stamp.json", expert_stamp.dump(1));

  const testing::CliResult reused = testing::RunCli(command);
  ASSERT_EQ(reused.exit_code, 0) << reused.err;
  EXPECT_THAT(reused.out, HasSubstr("reusing oracle"));
  EXPECT_THAT(reused.out, Not(HasSubstr("expert:")));
  EXPECT_EQ(ReadFile(oracle_dir + "/oracle.json"), oracle);
  EXPECT_EQ(ReadJsonFile(oracle_dir + "/oracle.stamp.json"), oracle_stamp);  // left as recorded

  // without the oracle, the expert's stamp of the older form is reused too: only the oracle is fitted
  std::filesystem::remove(oracle_dir + "/oracle.json");
  const testing::CliResult refit = testing::RunCli(command);
  ASSERT_EQ(refit.exit_code, 0) << refit.err;
  EXPECT_THAT(refit.out, HasSubstr("reusing expert"));
  EXPECT_EQ(ReadFile(oracle_dir + "/oracle.json"), oracle);

  // a recorded value that differs from today's recipe is a change: expert and oracle are made again
  Json changed = ReadJsonFile(oracle_dir + "/oracle.stamp.json");
  changed["demos"]["expert"]["discount"] = 0.5;
  WriteFileAtomic(oracle_dir + "/oracle.stamp.json", changed.dump(1));
  expert_stamp["discount"] = 0.5;
  WriteFileAtomic(oracle_dir + "/expert.stamp.json", expert_stamp.dump(1));
  // (its finished run was shaped with the oracle being replaced: ANewOracleUnderFinishedShapedRunsIsRefused)
  std::filesystem::remove_all(dir + "/out/sweep/runs");
  const testing::CliResult remade = testing::RunCli(command);
  ASSERT_EQ(remade.exit_code, 0) << remade.err;
  EXPECT_THAT(remade.out, Not(HasSubstr("reusing oracle")));
  EXPECT_THAT(remade.out, HasSubstr("expert:"));
  std::filesystem::remove_all(dir);
}

// A changed oracle recipe over a sweep with finished THOR runs is refused before the oracle is made
// again (the runs were shaped with the old one); with the runs moved aside it goes on.
TEST(ReproduceCliTest, ANewOracleUnderFinishedShapedRunsIsRefused) {
  const std::string dir = testing::MakeTempDir("thor_repro_reshape_");
  const std::string command = TinyExpertExperiment(dir, "reshape", /*attempts=*/1);
  ASSERT_EQ(testing::RunCli(command).exit_code, 0);
  const std::string oracle_file = dir + "/out/oracle/oracle.json";
  const std::string oracle = ReadFile(oracle_file);
  Json config = ReadJsonFile(dir + "/reshape.json");
  config["oracle"]["demo_steps"] = 90;  // another recipe
  WriteFileAtomic(dir + "/reshape.json", config.dump());
  const testing::CliResult refused = testing::RunCli(command);
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_THAT(refused.err, HasSubstr(oracle_file + " was made by another recipe than experiment 'reshape''s"));
  EXPECT_THAT(refused.err, HasSubstr("1 finished runs in " + dir + "/out/sweep/runs were shaped with it"));
  EXPECT_EQ(ReadFile(oracle_file), oracle);  // refused before anything was made

  std::filesystem::rename(dir + "/out/sweep/runs", dir + "/runs-of-the-old-oracle");
  const testing::CliResult again = testing::RunCli(command);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(ReadFile(oracle_file), oracle);
  EXPECT_THAT(again.out, HasSubstr("0 runs kept, 1 finished now"));
  std::filesystem::remove_all(dir);
}

TEST(ReproduceCliTest, UnknownFigureIsAClearError) {
  const testing::CliResult r = testing::RunCli("reproduce fig9z --quick");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("fig9z.json"));
}

}  // namespace
}  // namespace thor::exp
