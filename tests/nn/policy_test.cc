#include "thor/nn/policy.h"

#include <gtest/gtest.h>

#include <cmath>

#include "testing/grad_check.h"

namespace thor::nn {
namespace {

using testing::ExpectGradientsClose;
using testing::FiniteDifferenceGradient;

struct Fixture {
  Policy policy;
  Mat obs;
  Mat actions;
  Mat old_dist;
};

Fixture MakeSetup(PolicyKind kind, uint64_t seed) {
  Rng rng(seed);
  Fixture s;
  s.policy = Policy(kind, /*obs_dim=*/3, /*action_size=*/kind == PolicyKind::kCategorical ? 4 : 2,
                    /*hidden=*/{8, 5},  // the first layer through the dense kernels, the second through Eigen
                    Activation::kTanh, /*init_log_std=*/-0.3);
  s.policy.Init(rng, /*output_scale=*/1.0);
  const Index n = 7;
  s.obs.resize(3, n);
  for (Index i = 0; i < s.obs.size(); ++i) s.obs.data()[i] = rng.Normal();
  PolicyWorkspace ws;
  s.policy.Forward(s.obs, &ws);
  s.old_dist = ws.dist;
  s.actions.resize(s.policy.action_rows(), n);
  s.policy.Sample(ws.dist, rng, s.actions);
  // move the policy away from the old one so that gradients of KL and surrogate are non-trivial
  Vec p = s.policy.GetParams();
  for (Index i = 0; i < p.size(); ++i) p[i] += 0.2 * rng.Normal();
  s.policy.SetParams(p);
  return s;
}

double MeanOf(const Vec& v) { return v.mean(); }

class PolicyGradTest : public ::testing::TestWithParam<PolicyKind> {};

TEST_P(PolicyGradTest, DistributionsAreNormalisedAndKlOfSelfIsZero) {
  Fixture s = MakeSetup(GetParam(), 1);
  PolicyWorkspace ws;
  s.policy.Forward(s.obs, &ws);
  Vec kl(s.obs.cols());
  s.policy.Kl(ws.dist, ws.dist, kl);
  EXPECT_EQ(kl.cwiseAbs().maxCoeff(), 0.0);
  s.policy.Kl(s.old_dist, ws.dist, kl);
  EXPECT_GT(kl.minCoeff(), 0.0);
  if (GetParam() == PolicyKind::kCategorical) {
    for (Index j = 0; j < ws.dist.cols(); ++j) EXPECT_NEAR(ws.dist.col(j).array().exp().sum(), 1.0, 1e-14);
    // hand-computed entropy of a column
    Vec h(ws.dist.cols());
    s.policy.Entropy(ws.dist, h);
    double e = 0;
    for (Index i = 0; i < 4; ++i) e -= std::exp(ws.dist(i, 0)) * ws.dist(i, 0);
    EXPECT_NEAR(h[0], e, 1e-14);
  } else {
    Vec h(ws.dist.cols());
    s.policy.Entropy(ws.dist, h);
    EXPECT_NEAR(h[0], 2 * (0.5 * std::log(2 * M_PI * M_E)) + s.policy.log_std().sum(), 1e-12);
    // log-prob against the closed form for one sample
    Vec lp(ws.dist.cols());
    s.policy.LogProb(ws.dist, s.actions, lp);
    double ref = 0;
    for (int i = 0; i < 2; ++i) {
      const double sd = std::exp(s.policy.log_std()[i]);
      const double z = (s.actions(i, 0) - ws.dist(i, 0)) / sd;
      ref += -0.5 * z * z - std::log(sd * std::sqrt(2 * M_PI));
    }
    EXPECT_NEAR(lp[0], ref, 1e-12);
  }
}

TEST_P(PolicyGradTest, LogProbGradientMatchesFiniteDifferences) {
  Fixture s = MakeSetup(GetParam(), 2);
  Rng rng(5);
  Vec w(s.obs.cols());
  for (Index j = 0; j < w.size(); ++j) w[j] = rng.Normal();
  auto f = [&](const Vec& p) {
    Policy q = s.policy;
    q.SetParams(p);
    PolicyWorkspace ws;
    q.Forward(s.obs, &ws);
    Vec lp(s.obs.cols());
    q.LogProb(ws.dist, s.actions, lp);
    return lp.dot(w);
  };
  PolicyWorkspace ws;
  s.policy.Forward(s.obs, &ws);
  Vec g(s.policy.num_params());
  s.policy.LogProbGradient(s.obs, &ws, s.actions, w, g);
  ExpectGradientsClose(g, FiniteDifferenceGradient(f, s.policy.GetParams()), 1e-6);
}

TEST_P(PolicyGradTest, SurrogateGradientMatchesFiniteDifferences) {
  // L(theta) = mean_j exp(logp_theta - logp_old) A_j, away from theta_old
  Fixture s = MakeSetup(GetParam(), 3);
  Rng rng(6);
  const Index n = s.obs.cols();
  Vec adv(n);
  for (Index j = 0; j < n; ++j) adv[j] = rng.Normal();
  Vec logp_old(n);
  s.policy.LogProb(s.old_dist, s.actions, logp_old);
  auto f = [&](const Vec& p) {
    Policy q = s.policy;
    q.SetParams(p);
    PolicyWorkspace ws;
    q.Forward(s.obs, &ws);
    Vec lp(n);
    q.LogProb(ws.dist, s.actions, lp);
    return ((lp - logp_old).array().exp() * adv.array()).mean();
  };
  PolicyWorkspace ws;
  s.policy.Forward(s.obs, &ws);
  Vec lp(n);
  s.policy.LogProb(ws.dist, s.actions, lp);
  const Vec weights = ((lp - logp_old).array().exp() * adv.array()).matrix() / double(n);
  Vec g(s.policy.num_params());
  s.policy.LogProbGradient(s.obs, &ws, s.actions, weights, g);
  ExpectGradientsClose(g, FiniteDifferenceGradient(f, s.policy.GetParams()), 1e-6);
}

TEST_P(PolicyGradTest, KlGradientMatchesFiniteDifferences) {
  Fixture s = MakeSetup(GetParam(), 4);
  auto f = [&](const Vec& p) {
    Policy q = s.policy;
    q.SetParams(p);
    PolicyWorkspace ws;
    q.Forward(s.obs, &ws);
    Vec kl(s.obs.cols());
    q.Kl(s.old_dist, ws.dist, kl);
    return MeanOf(kl);
  };
  PolicyWorkspace ws;
  s.policy.Forward(s.obs, &ws);
  Vec g(s.policy.num_params());
  s.policy.KlGradient(s.obs, &ws, s.old_dist, g);
  ExpectGradientsClose(g, FiniteDifferenceGradient(f, s.policy.GetParams()), 1e-6);
}

TEST_P(PolicyGradTest, FisherVectorProductIsTheKlHessianByFiniteDifferences) {
  Fixture s = MakeSetup(GetParam(), 5);
  Rng rng(9);
  const Vec theta = s.policy.GetParams();
  PolicyWorkspace ws;
  s.policy.Forward(s.obs, &ws);
  const Mat current = ws.dist;
  Vec v(theta.size());
  for (Index i = 0; i < v.size(); ++i) v[i] = rng.Normal();
  Vec fv(theta.size());
  s.policy.FisherVectorProduct(s.obs, &ws, v, /*damping=*/0.0, fv);
  // central difference of the KL(current || .) gradient along v
  const double h = 3e-6;  // the truncation error (~h^2) must stay below the tolerance
  auto grad_at = [&](const Vec& p) {
    Policy q = s.policy;
    q.SetParams(p);
    PolicyWorkspace w2;
    q.Forward(s.obs, &w2);
    Vec g(p.size());
    q.KlGradient(s.obs, &w2, current, g);
    return g;
  };
  const Vec fd = (grad_at(theta + h * v) - grad_at(theta - h * v)) / (2 * h);
  ExpectGradientsClose(fv, fd, 1e-6);
  // damping adds damping * v, and the product is symmetric positive semi-definite
  Vec fv_damped(theta.size());
  s.policy.FisherVectorProduct(s.obs, &ws, v, 0.1, fv_damped);
  EXPECT_LT((fv_damped - fv - 0.1 * v).norm(), 1e-12 * fv_damped.norm());
  Vec u(theta.size()), fu(theta.size());
  for (Index i = 0; i < u.size(); ++i) u[i] = rng.Normal();
  s.policy.FisherVectorProduct(s.obs, &ws, u, 0.0, fu);
  EXPECT_NEAR(u.dot(fv), v.dot(fu), 1e-10 * fu.norm() * v.norm());
  EXPECT_GE(v.dot(fv), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Kinds, PolicyGradTest,
                         ::testing::Values(PolicyKind::kCategorical, PolicyKind::kGaussian),
                         [](const auto& param_info) {
                           return param_info.param == PolicyKind::kCategorical ? "Categorical" : "Gaussian";
                         });

TEST(PolicyTest, KlMatchesTheClosedFormsOnOneColumn) {
  // categorical: KL(p || q) = sum_i p_i log(p_i / q_i), with dists holding log-probabilities
  Policy cat(PolicyKind::kCategorical, /*obs_dim=*/2, /*action_size=*/3, {4});
  Mat p(3, 1), q(3, 1);
  p << std::log(0.2), std::log(0.5), std::log(0.3);
  q << std::log(0.6), std::log(0.1), std::log(0.3);
  Vec kl(1);
  cat.Kl(p, q, kl);
  EXPECT_NEAR(kl[0], 0.2 * std::log(0.2 / 0.6) + 0.5 * std::log(0.5 / 0.1) + 0.3 * std::log(1.0), 1e-15);
  EXPECT_NEAR(kl[0], 0.58499649848343, 1e-13);  // 0.2 ln(1/3) + 0.5 ln 5
  // diagonal Gaussian: per dimension log(sq / sp) + (sp^2 + (mp - mq)^2) / (2 sq^2) - 1/2, summed;
  // dists hold the means, then the log-stds
  Policy gauss(PolicyKind::kGaussian, /*obs_dim=*/2, /*action_size=*/2, {4});
  Mat gp(4, 1), gq(4, 1);
  const double mp0 = 0.3, mq0 = -0.2, sp0 = 0.5, sq0 = 1.5;
  const double mp1 = 1.0, mq1 = 1.4, sp1 = 2.0, sq1 = 0.8;
  gp << mp0, mp1, std::log(sp0), std::log(sp1);
  gq << mq0, mq1, std::log(sq0), std::log(sq1);
  auto term = [](double mp, double mq, double sp, double sq) {
    return std::log(sq / sp) + (sp * sp + (mp - mq) * (mp - mq)) / (2 * sq * sq) - 0.5;
  };
  gauss.Kl(gp, gq, kl);
  EXPECT_NEAR(kl[0], term(mp0, mq0, sp0, sq0) + term(mp1, mq1, sp1, sq1), 1e-14);
  // by hand: ln 3 + (0.25 + 0.25) / 4.5 - 0.5 = 0.7097...; ln 0.4 + (4 + 0.16) / 1.28 - 0.5 = 1.8337...
  EXPECT_NEAR(kl[0], 2.5434326679051, 1e-12);
  // KL is not symmetric
  gauss.Kl(gq, gp, kl);
  EXPECT_NEAR(kl[0], term(mq0, mp0, sq0, sp0) + term(mq1, mp1, sq1, sp1), 1e-14);
}

TEST(PolicyTest, CategoricalSamplingFollowsTheProbabilities) {
  Policy policy(PolicyKind::kCategorical, 1, 3, {});
  Mat dist(3, 1);
  dist << std::log(0.2), std::log(0.5), std::log(0.3);
  Rng rng(1);
  Mat a(1, 1);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 20000; ++i) {
    policy.Sample(dist, rng, a);
    ++counts[int(a(0, 0))];
  }
  EXPECT_NEAR(counts[0] / 20000.0, 0.2, 0.01);
  EXPECT_NEAR(counts[1] / 20000.0, 0.5, 0.012);
  EXPECT_NEAR(counts[2] / 20000.0, 0.3, 0.011);
}

}  // namespace
}  // namespace thor::nn
