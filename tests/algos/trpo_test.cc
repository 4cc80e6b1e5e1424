#include "thor/algos/trpo.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "testing/csv.h"
#include "testing/run_cli.h"
#include "thor/algos/policy_search.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"

namespace thor::algos {
namespace {

struct Problem {
  nn::Policy policy;
  Mat obs, actions, dist;
  Vec adv;
};

Problem MakeProblem(nn::PolicyKind kind, uint64_t seed, Index n = 200) {
  Rng rng(seed);
  Problem p;
  p.policy = nn::Policy(kind, 3, kind == nn::PolicyKind::kCategorical ? 3 : 2, {8}, nn::Activation::kTanh);
  p.policy.Init(rng, 1.0);
  p.obs.resize(3, n);
  for (Index i = 0; i < p.obs.size(); ++i) p.obs.data()[i] = rng.Normal();
  nn::PolicyWorkspace ws;
  p.policy.Forward(p.obs, &ws);
  p.dist = ws.dist;
  p.actions.resize(p.policy.action_rows(), n);
  p.policy.Sample(ws.dist, rng, p.actions);
  // advantages that favour action 0 / positive first action coordinate
  p.adv.resize(n);
  for (Index j = 0; j < n; ++j) p.adv[j] = (p.actions(0, j) < 0.5 ? 1.0 : -1.0) + 0.1 * rng.Normal();
  return p;
}

class TrpoTest : public ::testing::TestWithParam<nn::PolicyKind> {};

TEST_P(TrpoTest, FullStepSitsOnTheKlBoundAndImprovesTheSurrogate) {
  Problem p = MakeProblem(GetParam(), 1);
  TrpoOptions options;
  options.cg_iters = 200;  // exact solve on this small problem
  TrpoUpdater trpo(options);
  const Vec theta_old = p.policy.GetParams();
  const TrpoStepSummary s = trpo.Step(p.obs, p.actions, p.dist, p.adv, &p.policy);
  ASSERT_TRUE(s.accepted);
  const Vec delta = p.policy.GetParams() - theta_old;
  // 0.5 delta' (F + damping I) delta = frac^2 max_kl, at the old parameters
  nn::Policy old = p.policy;
  old.SetParams(theta_old);
  nn::PolicyWorkspace ws;
  old.Forward(p.obs, &ws);
  Vec fd(delta.size());
  old.FisherVectorProduct(p.obs, &ws, delta, options.cg_damping, fd);
  EXPECT_NEAR(0.5 * delta.dot(fd), s.step_fraction * s.step_fraction * options.max_kl, 1e-9);
  // the step is the natural direction: (F + damping I) delta is parallel to the surrogate's gradient
  // g = mean_j A_j grad log pi(a_j | s_j) at the old parameters, and points the same way
  Vec g(delta.size());
  old.LogProbGradient(p.obs, &ws, p.actions, p.adv / double(p.obs.cols()), g);
  EXPECT_GT(g.norm(), 0.0);
  EXPECT_LT((fd.normalized() - g.normalized()).norm(), 1e-4) << "cos " << fd.normalized().dot(g.normalized());
  // which a plain gradient step of the same KL would not be (F is not a multiple of I here)
  Vec fg(delta.size());
  old.FisherVectorProduct(p.obs, &ws, g, options.cg_damping, fg);
  EXPECT_GT((fg.normalized() - g.normalized()).norm(), 1e-2);
  // the reported improvement is the surrogate's, recomputed here
  nn::PolicyWorkspace ws_new;
  p.policy.Forward(p.obs, &ws_new);
  Vec lp_new(p.obs.cols()), lp_old(p.obs.cols());
  p.policy.LogProb(ws_new.dist, p.actions, lp_new);
  p.policy.LogProb(p.dist, p.actions, lp_old);
  const double surr = ((lp_new - lp_old).array().exp() * p.adv.array()).mean();
  EXPECT_NEAR(surr - p.adv.mean(), s.improvement, 1e-12);
  EXPECT_GT(s.improvement, 0.0);
  // the reported KL is the mean KL(old, new) over the batch
  Vec kl(p.obs.cols());
  p.policy.Kl(p.dist, ws_new.dist, kl);
  EXPECT_NEAR(s.kl, kl.mean(), 1e-14);
  EXPECT_GT(s.kl, 0.0);
  EXPECT_LT(s.kl, 2.0 * options.max_kl);
}

TEST_P(TrpoTest, ZeroAdvantagesKeepTheOldParameters) {
  Problem p = MakeProblem(GetParam(), 2);
  p.adv.setZero();
  TrpoUpdater trpo({});
  const Vec theta_old = p.policy.GetParams();
  const TrpoStepSummary s = trpo.Step(p.obs, p.actions, p.dist, p.adv, &p.policy);
  EXPECT_FALSE(s.accepted);
  EXPECT_EQ(s.step_fraction, 0.0);
  EXPECT_TRUE(p.policy.GetParams() == theta_old);
  EXPECT_EQ(s.kl, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Kinds, TrpoTest, ::testing::Values(nn::PolicyKind::kCategorical, nn::PolicyKind::kGaussian));

// Regression pin: the iteration-0 KL of a short fixed-seed CartPole run (TRPO-GAE, 600-step batch,
// 16-16 networks, seed 11), read from its progress.csv. It moves with any change to the rollout, the
// filter, the critic (its initial prediction enters iteration 0's advantages), CG or the line search.
// Measured with the critic's plain Glorot init and L2 on its biases (docs/method.md §5).
TEST(TrpoRegressionTest, IterationZeroKlOfAShortFixedSeedRunIsPinned) {
  PolicySearchConfig config;
  config.env = "CartPole-v1";
  config.iterations = 1;
  config.timesteps_per_batch = 600;
  config.policy_hidden = config.critic_hidden = {16, 16};
  config.seed = 11;
  config.precision = nn::Precision::kFloat64;  // the value pinned below is float64 arithmetic's
  const std::string dir = testing::MakeTempDir("thor_trpo_pin_") + "/run";
  RunOptions options;
  options.out_dir = dir;
  RunPolicySearch(config, /*oracle=*/{}, options);
  const auto rows = testing::ParseCsv(ReadFile(dir + "/progress.csv"));
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_EQ(rows[0].count("train/kl"), 1u);
  EXPECT_EQ(rows[0].at("time/iteration"), "0");
  // 1e-9 relative: the last bits may differ between machines (-march=native), a real change does not
  EXPECT_NEAR(std::stod(rows[0].at("train/kl")), 0.007147796108559596, 1e-9 * 0.0071);
  std::filesystem::remove_all(std::filesystem::path(dir).parent_path());
}

}  // namespace
}  // namespace thor::algos
