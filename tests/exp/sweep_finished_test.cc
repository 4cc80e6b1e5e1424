// A sweep keeps its finished runs as it did before a finished run directory was protected: `thor
// train` is not started on them again, and their files stay as they were.
#include <gtest/gtest.h>

#include <filesystem>

#include "testing/run_cli.h"
#include "testing/run_files.h"
#include "thor/algos/policy_search.h"
#include "thor/exp/sweep.h"

namespace thor::exp {
namespace {

TEST(SweepFinishedTest, ASweepKeepsItsFinishedRunsUntouched) {
  const std::string root = testing::MakeTempDir("thor_overwrite_sweep_");
  std::vector<RunSpec> runs;
  for (int seed = 0; seed < 2; ++seed) {
    RunSpec run;
    run.label = run.legend = "trpo";
    run.seed = seed;
    algos::PolicySearchConfig c;
    c.iterations = 3;
    c.timesteps_per_batch = 300;
    c.policy_hidden = c.critic_hidden = {8, 8};
    c.seed = uint64_t(seed);
    run.config = algos::ResolveBuiltin(c);
    run.dir = root + "/runs/" + algos::RunName(run.config);
    runs.push_back(run);
  }
  SweepOptions options;
  options.thor_binary = THOR_CLI_PATH;
  ASSERT_EQ(RunSweep(runs, options).completed, 2);
  const auto before0 = testing::DirectorySnapshot(runs[0].dir), before1 = testing::DirectorySnapshot(runs[1].dir);
  const SweepOutcome again = RunSweep(runs, options);
  EXPECT_EQ(again.skipped, 2);
  EXPECT_EQ(again.completed, 0);
  EXPECT_EQ(testing::DirectorySnapshot(runs[0].dir), before0);
  EXPECT_EQ(testing::DirectorySnapshot(runs[1].dir), before1);
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace thor::exp
