// The oracle check (exp/oracle_check.h) against values computed by hand: the expert's Monte-Carlo
// value on an LQR whose value is known in closed form, the step index restored on a sparse task, the
// error statistics and Theorem 2's bound of a given set of values, and the sampler's determinism.
#include "thor/exp/oracle_check.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "envs/lqr_env.h"
#include "thor/core/error.h"
#include "thor/envs/registry.h"

namespace thor::exp {
namespace {

using ::testing::HasSubstr;

// The LQR expert u = -gain x + sigma eps: a Gaussian policy without hidden layers. Its unfitted filter
// (count 0) passes x through (mean 0, std 1, clip 5 beyond every state reached here).
nn::Policy LinearExpert(double gain, double sigma) {
  nn::Policy policy(nn::PolicyKind::kGaussian, /*obs_dim=*/1, /*action_size=*/1, /*hidden=*/{});
  Vec params = Vec::Zero(policy.num_params());
  params[policy.net().weight_offset(0)] = -gain;
  params[policy.num_params() - 1] = std::log(sigma);
  policy.SetParams(params);
  return policy;
}

// The expert's discounted value on the LQR from (x, t), by the recursion from p_H = c_H = 0:
//   p_t = q + r gain^2 + gamma (a - b gain)^2 p_{t+1},   c_t = r sigma^2 + gamma (b^2 sigma^2 p_{t+1} + c_{t+1}),
// V_t(x) = -(p_t x^2 + c_t).
double LqrValue(const testing::LqrConfig& c, double gain, double sigma, double gamma, double x, int t) {
  double p = 0, cst = 0;
  for (int s = c.horizon - 1; s >= t; --s) {
    cst = c.r * sigma * sigma + gamma * (c.b * c.b * sigma * sigma * p + cst);
    p = c.q + c.r * gain * gain + gamma * (c.a - c.b * gain) * (c.a - c.b * gain) * p;
  }
  return -(p * x * x + cst);
}

envs::EnvFactory LqrFactory(const testing::LqrConfig& c) {
  return [c] { return std::make_unique<testing::LqrEnv>(c); };
}

SampledStates HandStates(const std::vector<double>& x, const std::vector<int>& t) {
  SampledStates s;
  s.states.resize(1, Index(x.size()));
  for (size_t j = 0; j < x.size(); ++j) s.states(0, Index(j)) = x[j];
  s.obs = s.states;
  s.time_steps = Eigen::Map<const IVec>(t.data(), Index(t.size()));
  return s;
}

// V^e = the LQR's closed form (plus `offset`), a function of (x, t).
class LqrOracle final : public algos::CostToGoOracle {
 public:
  LqrOracle(testing::LqrConfig c, double gain, double sigma, double gamma, double offset)
      : c_(c), gain_(gain), sigma_(sigma), gamma_(gamma), offset_(offset) {}
  void Values(const Eigen::Ref<const Mat>& raw_obs, const Eigen::Ref<const IVec>& t, Eigen::Ref<Vec> out) const override {
    for (Index j = 0; j < raw_obs.cols(); ++j) out[j] = LqrValue(c_, gain_, sigma_, gamma_, raw_obs(0, j), t[j]) + offset_;
  }
  int obs_dim() const override { return 1; }

 private:
  testing::LqrConfig c_;
  double gain_, sigma_, gamma_, offset_;
};

TEST(OracleCheckTest, LinearExpertActsAsWritten) {
  const nn::Policy expert = LinearExpert(/*gain=*/1.0, /*sigma=*/0.5);
  nn::PolicyWorkspace ws;
  expert.Forward((Mat(1, 1) << 2.0).finished(), &ws);
  EXPECT_DOUBLE_EQ(ws.dist(0, 0), -2.0);            // mean -gain x
  EXPECT_DOUBLE_EQ(ws.dist(1, 0), std::log(0.5));   // log-std
}

TEST(OracleCheckTest, MonteCarloValueMatchesTheClosedFormWithinItsStandardError) {
  const testing::LqrConfig c;  // a = 1, b = 0.5, q = 1, r = 0.1, H = 20
  const double gain = 1.0, sigma = 0.5, gamma = 0.9;
  const SampledStates at = HandStates({-1.5, 0.3, 1.0, 2.0, 0.0}, {0, 7, 15, 19, 19});
  const ExpertValues v = EstimateExpertValues(LqrFactory(c), LinearExpert(gain, sigma), nn::ObsFilter(1), at, gamma,
                                              c.horizon, /*rollouts=*/400, /*seed=*/5);
  for (Index j = 0; j < at.time_steps.size(); ++j) {
    const double truth = LqrValue(c, gain, sigma, gamma, at.states(0, j), at.time_steps[j]);
    EXPECT_GT(v.se[j], 0.0) << j;
    EXPECT_NEAR(v.mean[j], truth, 4.5 * v.se[j]) << "state " << j << " x " << at.states(0, j) << " t "
                                                 << at.time_steps[j];
  }
  // from t = H - 1 one step is left: V = -(q + r gain^2) x^2 - r sigma^2 = -4.4 - 0.025 at x = 2
  EXPECT_NEAR(LqrValue(c, gain, sigma, gamma, 2.0, 19), -4.425, 1e-12);
  // from x = 0 at t = H - 1 the return is -r sigma^2 eps^2: mean -0.025, std sqrt(2) r sigma^2, so the
  // standard error of 400 rollouts is sqrt(2) 0.025 / 20 = 0.00177 (the sample std of a chi-square(1)
  // varies by about 10% at 400 draws)
  EXPECT_NEAR(v.se[4], std::sqrt(2.0) * 0.025 / 20.0, 0.3 * std::sqrt(2.0) * 0.025 / 20.0);
  // every rollout from t runs H - t steps
  EXPECT_EQ(v.env_steps, 400 * (20 + 13 + 5 + 1 + 1));
}

TEST(OracleCheckTest, ResultsDoNotDependOnThreadsAndFollowTheSeed) {
  const testing::LqrConfig c;
  const SampledStates at = HandStates({-1.5, 0.3, 1.0}, {0, 7, 15});
  auto run = [&](uint64_t seed, int threads) {
    return EstimateExpertValues(LqrFactory(c), LinearExpert(1.0, 0.5), nn::ObsFilter(1), at, 0.9, c.horizon,
                                /*rollouts=*/8, seed, threads);
  };
  const ExpertValues a = run(1, 1), b = run(1, 2), d = run(2, 1);
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.se, b.se);
  EXPECT_NE(a.mean, d.mean);
}

TEST(OracleCheckTest, ProgressCountsEveryRolloutOverChunksAndChangesNothing) {
  const testing::LqrConfig c;
  const SampledStates at = HandStates({-1.5, 0.3, 1.0, 2.0, 0.0}, {0, 7, 15, 19, 3});
  // 1024 rollouts a state: two states per chunk of kOracleCheckMaxCopies copies, so three chunks
  const int rollouts = kOracleCheckMaxCopies / 2;
  std::vector<Index> seen;
  Index total_seen = 0;
  const ExpertValues with = EstimateExpertValues(LqrFactory(c), LinearExpert(1.0, 0.5), nn::ObsFilter(1), at, 0.9,
                                                 c.horizon, rollouts, /*seed=*/1, /*num_threads=*/1,
                                                 [&](Index done, Index total) {
                                                   seen.push_back(done);
                                                   total_seen = total;
                                                 });
  const ExpertValues without =
      EstimateExpertValues(LqrFactory(c), LinearExpert(1.0, 0.5), nn::ObsFilter(1), at, 0.9, c.horizon, rollouts, 1);
  EXPECT_EQ(with.mean, without.mean);
  EXPECT_EQ(with.se, without.se);
  EXPECT_EQ(total_seen, 5 * rollouts);
  ASSERT_FALSE(seen.empty());
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_EQ(seen.back(), 5 * rollouts);
  // the first chunk's rollouts from t = 0 and 7 end after 20 and 13 steps: none has ended after one
  EXPECT_EQ(seen.front(), 0);
  // the second chunk starts from the first chunk's count: its rollouts from t = 19 end after one step
  EXPECT_NE(std::find(seen.begin(), seen.end(), 3 * rollouts), seen.end());
}

TEST(OracleCheckTest, RestoresTheStepIndexOnASparseTask) {
  // SR-CartPole pays 1 on the step that reaches H without failing: from the upright rest state one
  // step before H the value is 1, two steps before gamma (a uniform expert cannot fail in two steps)
  const envs::EnvFactory make = [] { return envs::MakeEnv("SR-CartPole", envs::EnvOptions{/*horizon=*/50}); };
  nn::Policy uniform(nn::PolicyKind::kCategorical, /*obs_dim=*/4, /*action_size=*/2, {4});  // zero parameters
  SampledStates at;
  at.states = Mat::Zero(4, 2);
  at.obs = Mat::Zero(4, 2);
  at.time_steps = (IVec(2) << 49, 48).finished();
  const ExpertValues v = EstimateExpertValues(make, uniform, nn::ObsFilter(4), at, /*discount=*/0.9, /*horizon=*/50,
                                              /*rollouts=*/4, /*seed=*/0);
  EXPECT_DOUBLE_EQ(v.mean[0], 1.0);
  EXPECT_DOUBLE_EQ(v.mean[1], 0.9);
  EXPECT_DOUBLE_EQ(v.se[0], 0.0);
  EXPECT_EQ(v.env_steps, 4 * (1 + 2));
}

TEST(OracleCheckTest, ComparisonAgainstHandValues) {
  // errors +1 at t = 1 and -3 at t = 7; H = 10 in two bins [0, 5) and [5, 10)
  ExpertValues expert;
  expert.mean = (Vec(2) << -10.0, -4.0).finished();
  expert.se = (Vec(2) << 0.5, 1.5).finished();
  const IVec t = (IVec(2) << 1, 7).finished();
  const OracleComparison c =
      CompareOracle((Vec(2) << -9.0, -7.0).finished(), expert, t, /*horizon=*/10, /*discount=*/0.5, /*bins=*/2, {1, 2});
  EXPECT_EQ(c.overall.states, 2);
  EXPECT_DOUBLE_EQ(c.overall.mean_abs, 2.0);
  EXPECT_DOUBLE_EQ(c.overall.max_abs, 3.0);
  EXPECT_DOUBLE_EQ(c.overall.bias, -1.0);
  EXPECT_DOUBLE_EQ(c.overall.rmse, std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(c.overall.mean_se, 1.0);
  EXPECT_DOUBLE_EQ(c.overall.oracle_mean, -8.0);
  EXPECT_DOUBLE_EQ(c.overall.expert_mean, -7.0);
  ASSERT_EQ(c.bins.size(), 2u);
  EXPECT_EQ(c.bins[0].t_begin, 0);
  EXPECT_EQ(c.bins[0].t_end, 5);
  EXPECT_EQ(c.bins[1].t_end, 10);
  EXPECT_DOUBLE_EQ(c.bins[0].bias, 1.0);
  EXPECT_DOUBLE_EQ(c.bins[1].bias, -3.0);
  EXPECT_DOUBLE_EQ(c.bins[1].mean_se, 1.5);
  // 2 gamma^k eps / (1 - gamma^k): k = 1: 2 eps; k = 2: 2 eps / 3
  ASSERT_EQ(c.bounds.size(), 2u);
  EXPECT_EQ(c.bounds[0].horizon_k, 1);
  EXPECT_DOUBLE_EQ(c.bounds[0].with_mean_abs, 4.0);
  EXPECT_DOUBLE_EQ(c.bounds[0].with_max_abs, 6.0);
  EXPECT_DOUBLE_EQ(c.bounds[1].with_mean_abs, 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(c.bounds[1].with_max_abs, 2.0);
  // the noise: |errors| 1 and 3 have a sample std of sqrt(2), so the mean's SE is 1; the max of two
  // draws from {1, 3} is 1 with probability 1/4, a std of sqrt(0.75); both |errors| are within 2 SE
  // of their states' V^e (1 - 2 * 0.5, 3 - 2 * 1.5); 5 - (0.25 + 2.25) / 2 is the noise-free MSE
  EXPECT_DOUBLE_EQ(c.overall.mean_abs_se, 1.0);
  EXPECT_NEAR(c.overall.max_abs_se, std::sqrt(0.75), 0.05);
  EXPECT_DOUBLE_EQ(c.overall.max_abs_beyond_noise, 0.0);
  EXPECT_DOUBLE_EQ(c.overall.rmse_noise_corrected, std::sqrt(3.75));
  EXPECT_DOUBLE_EQ(c.bins[0].max_abs_se, 0.0);  // one state: every draw is it
  ExpertValues precise = expert;
  precise.se = (Vec(2) << 0.1, 0.5).finished();
  const OracleComparison p = CompareOracle((Vec(2) << -9.0, -7.0).finished(), precise, t, 10, 0.5, 2, {1});
  EXPECT_DOUBLE_EQ(p.overall.max_abs_beyond_noise, 2.0);  // 3 - 2 * 0.5
  EXPECT_DOUBLE_EQ(p.overall.rmse_noise_corrected, std::sqrt(5.0 - 0.13));
  // an empty bin is reported empty
  const OracleComparison e = CompareOracle((Vec(2) << -9.0, -7.0).finished(), expert, t, 10, 0.5, /*bins=*/5, {});
  EXPECT_EQ(e.bins[1].states, 0);
  EXPECT_EQ(e.bins[3].states, 1);
}

TEST(OracleCheckTest, ExactOracleHasNoErrorAndAnOffsetOneIsItsOffset) {
  // states from the (nearly deterministic) expert's own rollouts; the MC value is then exact
  const testing::LqrConfig c;
  const double gain = 1.0, sigma = 1e-9, gamma = 0.95;
  const nn::Policy expert = LinearExpert(gain, sigma);
  const SampledStates at = SampleStates(LqrFactory(c), StatePolicy{&expert, nn::ObsFilter(1), false}, /*episodes=*/6,
                                        /*states=*/40, /*seed=*/3);
  ASSERT_EQ(at.time_steps.size(), 40);
  EXPECT_EQ(at.pool_steps, 6 * c.horizon);
  EXPECT_EQ(at.obs, at.states);  // the LQR observes its state
  for (Index j = 0; j < 40; ++j) EXPECT_TRUE(at.time_steps[j] >= 0 && at.time_steps[j] < c.horizon);
  const ExpertValues v = EstimateExpertValues(LqrFactory(c), expert, nn::ObsFilter(1), at, gamma, c.horizon,
                                              /*rollouts=*/2, /*seed=*/0);
  for (double offset : {0.0, 2.5}) {
    const LqrOracle oracle(c, gain, sigma, gamma, offset);
    Vec values(40);
    oracle.Values(at.obs, at.time_steps, values);
    const OracleComparison r = CompareOracle(values, v, at.time_steps, c.horizon, gamma, /*bins=*/4, {1});
    EXPECT_NEAR(r.overall.bias, offset, 1e-6);
    EXPECT_NEAR(r.overall.mean_abs, offset, 1e-6);
    EXPECT_NEAR(r.overall.max_abs, offset, 1e-6);
    EXPECT_LT(r.overall.mean_se, 1e-6);
  }
}

TEST(OracleCheckTest, SamplingIsDeterministicAndItsStatesRestore) {
  const envs::EnvFactory make = [] { return envs::MakeEnv("Acrobot-v1", envs::EnvOptions{/*horizon=*/100}); };
  const SampledStates a = SampleStates(make, StatePolicy{}, /*episodes=*/4, /*states=*/30, /*seed=*/7);
  const SampledStates b = SampleStates(make, StatePolicy{}, 4, 30, 7, /*num_threads=*/2);
  const SampledStates d = SampleStates(make, StatePolicy{}, 4, 30, 8);
  EXPECT_EQ(a.states, b.states);
  EXPECT_EQ(a.time_steps, b.time_steps);
  EXPECT_NE(a.states, d.states);
  EXPECT_LE(a.pool_steps, 4 * 100);
  EXPECT_EQ(a.episode_returns.size(), 4);
  std::unique_ptr<envs::Env> env = make();
  Vec obs(env->obs_dim());
  for (Index j = 0; j < 30; ++j) {
    EXPECT_TRUE(a.time_steps[j] >= 0 && a.time_steps[j] < 100);
    if (j > 0) {
      EXPECT_LE(a.time_steps[j - 1], a.time_steps[j]);  // visiting order: lock step
    }
    env->SetState(a.states.col(j));
    env->Observe(obs);
    EXPECT_LT((obs - a.obs.col(j)).cwiseAbs().maxCoeff(), 1e-6) << j;
  }
}

TEST(OracleCheckTest, BadInputIsNamed) {
  const testing::LqrConfig c;
  // uniformly random actions on an unbounded action space
  try {
    SampleStates(LqrFactory(c), StatePolicy{}, 2, 5, 0);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("bounded action space"));
  }
  // more states than the episodes made steps
  const nn::Policy expert = LinearExpert(1.0, 0.5);
  try {
    SampleStates(LqrFactory(c), StatePolicy{&expert, nn::ObsFilter(1), false}, 2, 41, 0);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("2 episodes made 40 steps, fewer than the 41 states"));
  }
  // a policy of another size
  const nn::Policy wide(nn::PolicyKind::kGaussian, 3, 1, {});
  EXPECT_THROW(SampleStates(LqrFactory(c), StatePolicy{&wide, nn::ObsFilter(3), false}, 2, 5, 0), Error);
  // a step index outside [0, H), one rollout
  try {
    EstimateExpertValues(LqrFactory(c), expert, nn::ObsFilter(1), HandStates({1.0}, {20}), 0.9, 20, 2, 0);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("step index 20, outside [0, H = 20)"));
  }
  EXPECT_THROW(EstimateExpertValues(LqrFactory(c), expert, nn::ObsFilter(1), HandStates({1.0}, {0}), 0.9, 20, 1, 0),
               Error);

  // the config names the field, the value and the range
  OracleCheckConfig config;
  config.oracle = "o.json";
  config.expert = "e";
  std::string error;
  EXPECT_TRUE(config.Validate(&error)) << error;
  config.rollouts = 1;
  EXPECT_FALSE(config.Validate(&error));
  EXPECT_THAT(error, HasSubstr("rollouts must be >= 2, got 1"));
  config.rollouts = 8;
  config.states = 0;
  EXPECT_FALSE(config.Validate(&error));
  EXPECT_THAT(error, HasSubstr("states must be >= 1, got 0"));
  config.states = 10;
  config.set = ConfigOverrides<algos::PolicySearchConfig>::FromJson(Json{{"seed", 3}}, "test");
  EXPECT_FALSE(config.Validate(&error));
  EXPECT_THAT(error, HasSubstr("describe the initial policy"));
  config.set = {};
  config.oracle.clear();
  EXPECT_FALSE(config.Validate(&error));
  EXPECT_THAT(error, HasSubstr("oracle"));
}

}  // namespace
}  // namespace thor::exp
