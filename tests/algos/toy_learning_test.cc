// Learning on the toy tasks with known optimal returns (tests/envs/identity_env.h, lqr_env.h), trained
// through the env-factory entry point, as a user's own task would be: TRPO-GAE must approach the
// optimum on every seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "envs/identity_env.h"
#include "envs/lqr_env.h"
#include "testing/run_cli.h"
#include "thor/algos/checkpoint.h"
#include "thor/algos/evaluate.h"
#include "thor/algos/policy_search.h"

namespace thor::algos {
namespace {

PolicySearchConfig ToyConfig(const std::string& env, int seed) {
  PolicySearchConfig c;
  c.env = env;
  c.seed = uint64_t(seed);
  c.policy_hidden = c.critic_hidden = {16, 16};
  return c;
}

RunResult Train(const PolicySearchConfig& c, const envs::EnvFactory& make_env, std::string* out_dir = nullptr) {
  RunOptions options;
  options.out_dir = testing::MakeTempDir("thor_toy_") + "/" + RunName(Resolve(c, make_env()->horizon()));
  if (out_dir != nullptr) *out_dir = options.out_dir;
  return RunPolicySearch(c, make_env, nullptr, options);
}

double LastMean(const RunResult& r, int last) {
  double sum = 0;
  for (size_t i = r.curve.size() - last; i < r.curve.size(); ++i) sum += r.curve[i].ep_reward_mean;
  return sum / last;
}

TEST(ToyLearningTest, TrpoLearnsTheIdentity) {
  const testing::IdentityEnv probe;
  for (int seed = 0; seed < 3; ++seed) {
    PolicySearchConfig c = ToyConfig("Identity", seed);
    c.iterations = 15;
    c.timesteps_per_batch = 500;
    const RunResult r = Train(c, [] { return std::make_unique<testing::IdentityEnv>(); });
    EXPECT_NEAR(r.curve.front().ep_reward_mean, probe.RandomReturn(), 1.0) << "seed " << seed;
    EXPECT_GT(LastMean(r, 3), 0.95 * probe.OptimalReturn()) << "seed " << seed;
  }
}

// The deterministic policy (the Gaussian's mean) against the exact optimum -P_0 E[x_0^2] and the best
// stationary linear feedback u = -k x, which a policy of x alone can at most reach.
TEST(ToyLearningTest, TrpoApproachesTheLqrOptimum) {
  const testing::LqrEnv probe;
  const double optimum = probe.OptimalExpectedReturn();
  double best_stationary = -1e300;
  for (double k = 0; k <= 4; k += 1e-3) best_stationary = std::max(best_stationary, probe.StationaryExpectedReturn(k));
  ASSERT_LT(best_stationary, optimum);
  ASSERT_GT(best_stationary, 1.05 * optimum);  // time-invariance costs little here
  const envs::EnvFactory make_env = [] { return std::make_unique<testing::LqrEnv>(); };
  for (int seed = 0; seed < 3; ++seed) {
    PolicySearchConfig c = ToyConfig("LQR", seed);
    c.iterations = 60;
    c.timesteps_per_batch = 1000;
    std::string dir;
    const RunResult r = Train(c, make_env, &dir);
    const EvalResult greedy =
        EvaluatePolicy(LoadCheckpoint(dir + "/policy.bin"), make_env, /*episodes=*/2000, /*deterministic=*/true, 1);
    EXPECT_LT(r.curve.front().ep_reward_mean, 10 * optimum) << "seed " << seed;
    // measured: -60 to -48 at first, -0.465 to -0.491 after 60 iterations (optimum -0.435)
    EXPECT_GT(greedy.mean, 1.25 * optimum) << "seed " << seed;
  }
}

}  // namespace
}  // namespace thor::algos
