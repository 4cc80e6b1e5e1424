// Callbacks on a run: EvalCallback's rows are the evaluation of the policy at those iterations, the
// same on every repeat and after a resumption; StopAtRewardCallback (stop_early) ends the run finished
// with stopped_at; a caller's callback runs after the run's own, and before the state.
#include "thor/algos/run_callback.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "testing/run_cli.h"
#include "testing/run_files.h"
#include "thor/algos/checkpoint.h"
#include "thor/algos/evaluate.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/json_config.h"
#include "thor/core/rng.h"

namespace thor::algos {
namespace {

PolicySearchConfig Small() {
  PolicySearchConfig c;
  c.env = "CartPole-v1";
  c.iterations = 5;
  c.timesteps_per_batch = 400;
  c.policy_hidden = c.critic_hidden = {16, 16};
  c.seed = 5;
  return ResolveBuiltin(c);
}

struct Interrupted {};

// A run of Small() in `dir` with an EvalCallback every `eval_every` iterations (3 episodes), throwing out
// of the loop at iteration `stop_at`'s row (-1: never).
RunResult RunWithEval(const std::string& dir, int eval_every, int state_every, int stop_at = -1) {
  const PolicySearchConfig c = Small();
  RunOptions options;
  options.out_dir = dir;
  options.schedule.state_every = state_every;
  options.callbacks.push_back(std::make_shared<EvalCallback>(BuiltinEnvFactory(c), eval_every, /*episodes=*/3,
                                                             /*deterministic=*/true, /*seed=*/77));
  options.on_iteration = [stop_at](const IterationStats& s) {
    if (s.iteration == stop_at) throw Interrupted{};
  };
  return RunPolicySearch(c, RunOracle(), options);
}

TEST(RunCallbackTest, EvalRowsAreTheEvaluationOfThePolicyAtThoseIterations) {
  const std::string dir = testing::MakeTempDir("thor_eval_cb_") + "/run";
  RunWithEval(dir, /*eval_every=*/2, /*state_every=*/1);
  const std::vector<std::string> rows = testing::FileLines(dir + "/eval.csv");
  ASSERT_EQ(rows.size(), 4u);  // the header, iterations 1 and 3 (every 2), and 4 (the last)
  EXPECT_EQ(rows[0], "time/iteration,time/env_steps,eval/return_mean,eval/return_std,eval/return_min,"
                     "eval/return_max,eval/episodes");
  EXPECT_EQ(rows[1].substr(0, 2), "1,");
  EXPECT_EQ(rows[2].substr(0, 2), "3,");
  EXPECT_EQ(rows[3].substr(0, 2), "4,");
  // the last row is the final policy.bin evaluated with the same episodes and seed
  const PolicySearchConfig c = Small();
  const EvalResult last = EvaluatePolicy(LoadCheckpoint(dir + "/policy.bin"), BuiltinEnvFactory(c), 3,
                                         /*deterministic=*/true, DeriveSeed(77, uint64_t(4)));
  const std::vector<std::string> progress = testing::FileLines(dir + "/progress.csv");
  const std::string env_steps = progress.back().substr(progress.back().find(',') + 1);
  EXPECT_EQ(rows[3], Str("4,", env_steps.substr(0, env_steps.find(',')), ",", FormatDouble(last.mean), ",",
                         FormatDouble(last.std), ",", FormatDouble(*std::min_element(last.returns.begin(), last.returns.end())),
                         ",", FormatDouble(*std::max_element(last.returns.begin(), last.returns.end())), ",3"));
  // evaluation changes no training number
  const std::string plain = testing::MakeTempDir("thor_eval_cb_plain_") + "/run";
  RunOptions options;
  options.out_dir = plain;
  RunPolicySearch(c, RunOracle(), options);
  EXPECT_EQ(testing::ProgressWithoutTime(plain), testing::ProgressWithoutTime(dir));
  EXPECT_FALSE(FileExists(plain + "/eval.csv"));
}

TEST(RunCallbackTest, AResumedRunsEvalRowsAreTheUninterruptedRunsRows) {
  const std::string root = testing::MakeTempDir("thor_eval_cb_resume_");
  RunWithEval(root + "/whole", /*eval_every=*/1, /*state_every=*/2);
  // the state after iteration 1 (next 2); rows 0-2 written when iteration 3's row throws
  EXPECT_THROW(RunWithEval(root + "/cut", 1, 2, /*stop_at=*/3), Interrupted);
  ASSERT_EQ(testing::FileLines(root + "/cut/eval.csv").size(), 4u);
  const RunResult resumed = RunWithEval(root + "/cut", 1, 2);
  EXPECT_EQ(resumed.resumed_at, 2);
  EXPECT_EQ(ReadFile(root + "/cut/eval.csv"), ReadFile(root + "/whole/eval.csv"));
  EXPECT_EQ(testing::FileLines(root + "/whole/eval.csv").size(), 6u);
}

TEST(RunCallbackTest, StopEarlyEndsTheRunFinishedWithStoppedAt) {
  const std::string dir = testing::MakeTempDir("thor_stop_cb_") + "/run";
  RunOptions options;
  options.out_dir = dir;
  options.schedule.stop_early = true;
  options.schedule.stop_reward = 0.0;  // any CartPole episode pays more
  const RunResult r = RunPolicySearch(Small(), RunOracle(), options);
  EXPECT_EQ(r.curve.size(), 1u);
  EXPECT_EQ(r.stopped_at, 1);
  const Json summary = ReadJsonFile(dir + "/summary.json");
  EXPECT_EQ(summary["status"], "complete");
  EXPECT_EQ(summary["stopped_at"], 1);
  // the schedule is recorded beside the config, as files always held it
  EXPECT_EQ(ReadJsonFile(dir + "/config.json")["config"]["stop_early"], true);
  EXPECT_FALSE(FileExists(dir + "/state.json"));
}

// Notes the iterations it sees and whether the state of the iteration before is on disk by then.
class Witness : public RunCallback {
 public:
  explicit Witness(std::vector<std::string>* seen) : seen_(seen) {}
  void AtStart(RunDir& dir, int first) override { seen_->push_back(Str("start ", first, " ", dir.path().empty())); }
  RunControl AfterIteration(const RunProgress& run) override {
    seen_->push_back(Str(run.iteration, run.last ? " last" : ""));
    return RunControl::kContinue;
  }

 private:
  std::vector<std::string>* seen_;
};

TEST(RunCallbackTest, ACallerCallbackSeesEveryIterationOnce) {
  std::vector<std::string> seen;
  RunOptions options;
  options.out_dir = testing::MakeTempDir("thor_witness_cb_") + "/run";
  options.callbacks.push_back(std::make_shared<Witness>(&seen));
  PolicySearchConfig c = Small();
  c.iterations = 3;
  RunPolicySearch(c, RunOracle(), options);
  EXPECT_EQ(seen, (std::vector<std::string>{"start 0 0", "0", "1", "2 last"}));
  options.callbacks = {nullptr};
  EXPECT_THROW(RunPolicySearch(c, RunOracle(), options), Error);
}

TEST(RunCallbackTest, TheScheduleSplitsOffAFilesKeys) {
  Json keys = {{"env", "Acrobot-v1"}, {"num_threads", 2}, {"state_every", 0}, {"max_kl", 0.02}};
  const RunSchedule s = TakeSchedule(&keys, "t");
  EXPECT_EQ(s.num_threads, 2);
  EXPECT_EQ(s.state_every, 0);
  EXPECT_EQ(s.checkpoint_every, 0);
  EXPECT_EQ(keys, (Json{{"env", "Acrobot-v1"}, {"max_kl", 0.02}}));
  Json bad = {{"num_threads", 0}};
  EXPECT_THROW(TakeSchedule(&bad, "t"), Error);
  // a file's form holds both, and reads back into both
  PolicySearchConfig c;
  c.max_kl = 0.03;
  RunSchedule schedule;
  schedule.checkpoint_every = 4;
  const RunConfigFile back = RunConfigFromJson(RunConfigJson(c, "o.json", schedule), "t");
  EXPECT_EQ(back.config.ToJson(), c.ToJson());
  EXPECT_EQ(back.schedule.ToJson(), schedule.ToJson());
  EXPECT_EQ(back.oracle_file, "o.json");
  EXPECT_THROW(PolicySearchConfig::FromJson({{"num_threads", 2}}, "t"), Error);  // not a learner setting
}

}  // namespace
}  // namespace thor::algos
