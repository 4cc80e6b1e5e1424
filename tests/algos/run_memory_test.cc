// The memory check before a run allocates: the estimate against hand-computed sizes, the message
// naming the setting behind the largest part, `thor train` exiting 2 with it for a batch, a horizon
// and networks no machine holds, and an allocation failure past the check becoming an error too.
#include "thor/algos/run_memory.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <filesystem>
#include <new>

#include "envs/step_fn_env.h"
#include "testing/run_cli.h"
#include "thor/core/error.h"
#include "thor/core/memory.h"
#include "thor/core/run_dir.h"

namespace thor::algos {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

PolicySearchConfig Resolved() {
  PolicySearchConfig c;
  c.env = "CartPole-v1";
  c.horizon = c.horizon_k = 500;
  c.timesteps_per_batch = 5000;
  c.num_envs = 2;
  c.policy_hidden = {64, 64};
  c.critic_hidden = {32};
  c.precision = nn::Precision::kFloat64;
  return c;
}

TEST(RunMemoryTest, EstimateCountsBuffersActivationsAndParametersByHand) {
  // CartPole: 4 observations, Discrete(2): a step row holds 4 + 4 observations, 1 action, 2 logits,
  // reward and step index = 13 doubles
  const RunMemory m = EstimateRunMemory(Resolved(), /*obs_dim=*/4, envs::Space::Discrete(2));
  // 2 copies of (5000 / 2 + 2 * 500 + 16) = 3516 steps
  EXPECT_DOUBLE_EQ(m.rollout, 8.0 * 2 * 3516 * 13);
  // 5000 steps of 13 + 4 + 1 + 5 doubles and 64 + 64 + 32 double activations
  EXPECT_DOUBLE_EQ(m.update, 5000.0 * (8 * 23 + 8 * 160));
  // policy 4-64-64-2: 320 + 4160 + 130; critic 5-32-1: 192 + 33; four vectors of each
  EXPECT_DOUBLE_EQ(m.networks, 8.0 * 4 * (4610 + 225));
  EXPECT_DOUBLE_EQ(m.total(), m.rollout + m.update + m.networks);
  // float32 halves the activations; two ranks split copies and steps; a Gaussian policy records
  // its mean and log-std
  PolicySearchConfig f = Resolved();
  f.precision = nn::Precision::kFloat32;
  EXPECT_DOUBLE_EQ(EstimateRunMemory(f, 4, envs::Space::Discrete(2)).update, 5000.0 * (8 * 23 + 4 * 160));
  const RunMemory two = EstimateRunMemory(Resolved(), 4, envs::Space::Discrete(2), /*ranks=*/2);
  EXPECT_DOUBLE_EQ(two.rollout, m.rollout / 2);
  EXPECT_DOUBLE_EQ(two.update, m.update / 2);
  EXPECT_DOUBLE_EQ(two.networks, m.networks);
  const RunMemory box = EstimateRunMemory(Resolved(), 4, envs::Space::Box(Vec::Zero(3), Vec::Ones(3)));
  EXPECT_DOUBLE_EQ(box.rollout, 8.0 * 2 * 3516 * (8 + 3 + 6 + 2));
}

TEST(RunMemoryTest, ShortfallNamesTheSettingBehindTheLargestPart) {
  const PolicySearchConfig c = Resolved();
  const RunMemory m = EstimateRunMemory(c, 4, envs::Space::Discrete(2));
  EXPECT_EQ(MemoryShortfall(c, m, m.total()), "");
  EXPECT_EQ(MemoryShortfall(c, m, std::numeric_limits<double>::infinity()), "");
  PolicySearchConfig batch = c, horizon = c, hidden = c;
  batch.timesteps_per_batch = 2000000000;
  horizon.horizon = 2000000000;
  hidden.policy_hidden = {100000, 100000};
  const envs::Space two = envs::Space::Discrete(2);
  const std::string b = MemoryShortfall(batch, EstimateRunMemory(batch, 4, two), 8e9);
  EXPECT_THAT(b, HasSubstr("the update holds every step of a batch of timesteps_per_batch 2000000000"));
  EXPECT_THAT(b, HasSubstr("8.0 GB are available to this process"));
  EXPECT_THAT(b, HasSubstr("; lower timesteps_per_batch"));
  const std::string h = MemoryShortfall(horizon, EstimateRunMemory(horizon, 4, two), 8e9);
  EXPECT_THAT(h, HasSubstr("horizon 2000000000): 832.0 GB"));
  EXPECT_THAT(h, HasSubstr("; lower horizon"));
  const std::string n = MemoryShortfall(hidden, EstimateRunMemory(hidden, 4, two), 8e9, /*ranks_here=*/4);
  EXPECT_THAT(n, HasSubstr("the networks (policy_hidden 100000,100000, critic_hidden 32)"));
  EXPECT_THAT(n, HasSubstr("of memory per rank, and 8.0 GB are available to each of the 4 ranks on this machine"));
  EXPECT_THAT(n, HasSubstr("; lower policy_hidden"));
}

TEST(RunMemoryTest, AvailableMemoryIsPositiveAndBelowTheMachines) {
  const double available = AvailableMemoryBytes();
  EXPECT_GT(available, 0);
  EXPECT_FALSE(std::isinf(available)) << "MemAvailable of /proc/meminfo is known on Linux";
  EXPECT_EQ(FormatBytes(1.5e9), "1.5 GB");
  EXPECT_EQ(FormatBytes(999), "999 bytes");
  EXPECT_EQ(LocalRanks(1), 1);
}

// The three sizes that used to end `thor train` with std::bad_alloc (SIGABRT): exit 2 naming the
// setting, before anything is allocated or written.
TEST(RunMemoryTest, OversizedSettingsExitTwoNamingTheSetting) {
  const std::string root = testing::MakeTempDir("thor_memory_");
  struct Case {
    std::string flag, lower;
  };
  for (const Case& c : {Case{"--batch 2000000000", "lower timesteps_per_batch"}, Case{"--horizon 2000000000", "lower horizon"},
                        Case{"--hidden 100000,100000", "lower policy_hidden"}}) {
    const std::string dir = root + "/run";
    const testing::CliResult r = testing::RunCli("train --env CartPole-v1 --iters 1 --quiet " + c.flag + " --out " + dir);
    EXPECT_EQ(r.exit_code, 2) << c.flag << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("error: config: the run needs at least ")) << c.flag;
    EXPECT_THAT(r.err, HasSubstr(c.lower)) << c.flag;
    EXPECT_THAT(r.err, Not(HasSubstr("bad_alloc"))) << c.flag;
    EXPECT_FALSE(std::filesystem::exists(dir)) << c.flag << ": the refused run wrote its directory";
    std::printf("%s: %s", c.flag.c_str(), r.err.c_str());
  }
  std::filesystem::remove_all(root);
}

// An env whose steps fail to allocate, as an allocation past the check would.
std::unique_ptr<envs::Env> StarvedEnv() {
  return std::make_unique<testing::StepFnEnv>("Starved-v0", []() -> envs::StepResult { throw std::bad_alloc(); });
}

TEST(RunMemoryTest, AnAllocationFailurePastTheCheckBecomesAnError) {
  const std::string dir = testing::MakeTempDir("thor_starved_") + "/run";
  PolicySearchConfig c;
  c.env = "Starved-v0";
  c.iterations = 1;
  c.timesteps_per_batch = 100;
  RunOptions options;
  options.out_dir = dir;
  try {
    RunPolicySearch(c, [] { return StarvedEnv(); }, nullptr, options);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("out of memory (std::bad_alloc) in the run of Starved-v0 into '" + dir + "'"));
    EXPECT_THAT(e.what(), HasSubstr("timesteps_per_batch 100, horizon the task's, num_envs 1, policy_hidden 64,64"));
  }
  EXPECT_FALSE(RunDir::IsFinished(dir));
  std::filesystem::remove_all(std::filesystem::path(dir).parent_path());
}

}  // namespace
}  // namespace thor::algos
