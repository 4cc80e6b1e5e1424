#include "thor/algos/oracle_fit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "thor/core/error.h"
#include "thor/core/rng.h"

namespace thor::algos {
namespace {

using ::testing::HasSubstr;

Vec V(std::initializer_list<double> x) {
  Vec v(static_cast<Index>(x.size()));
  Index i = 0;
  for (double a : x) v(i++) = a;
  return v;
}

// ------------------------------------------------------------------------------------------------
// targets by hand: rewards (1, 2, 3), f = (10, 20, 30, f_T), gamma 0.5

TEST(OracleTargetsTest, OneStepTargets) {
  Vec y(3);
  NStepTargets(V({1, 2, 3}), V({10, 20, 30, 0}), 0.5, /*lookahead=*/1, y);
  EXPECT_EQ(y, V({1 + 0.5 * 20, 2 + 0.5 * 30, 3 + 0.5 * 0}));
}

TEST(OracleTargetsTest, TwoStepTargetsCutAtThePathEnd) {
  Vec y(3);
  NStepTargets(V({1, 2, 3}), V({10, 20, 30, 8}), 0.5, /*lookahead=*/2, y);
  // y_0 = 1 + 0.5*2 + 0.25*f(s_2); y_1 = 2 + 0.5*3 + 0.25*f(s_3); y_2 = 3 + 0.5*f(s_3)
  EXPECT_EQ(y, V({1 + 1 + 0.25 * 30, 2 + 1.5 + 0.25 * 8, 3 + 0.5 * 8}));
}

TEST(OracleTargetsTest, LongLookaheadIsTheMonteCarloReturn) {
  Vec y(3), g(3);
  NStepTargets(V({1, 2, 3}), V({10, 20, 30, 0}), 0.5, /*lookahead=*/49, y);
  EXPECT_EQ(y, V({1 + 0.5 * 2 + 0.25 * 3, 2 + 0.5 * 3, 3}));
  DiscountedReturns(V({1, 2, 3}), 0.5, /*end_value=*/0.0, g);
  EXPECT_EQ(g, y);
  DiscountedReturns(V({1, 2, 3}), 0.5, /*end_value=*/8.0, g);
  EXPECT_EQ(g(0), 2.75 + 0.125 * 8);
}

data::Episode ThreeStepEpisode(bool terminated, bool truncated, int t0) {
  data::Episode ep;
  ep.observations = Mat::Zero(1, 4);
  ep.actions = Mat::Zero(1, 3);
  ep.rewards = V({1, 2, 3});
  ep.terminations = {0, 0, uint8_t(terminated)};
  ep.truncations = {0, 0, uint8_t(truncated)};
  ep.time_steps = {t0, t0 + 1, t0 + 2, t0 + 3};
  return ep;
}

TEST(OracleTargetsTest, TerminalStateValueIsZero) {
  const Vec f = V({10, 20, 30, 99});  // f(s_T) = 99 must be ignored after termination
  Vec y(3);
  EpisodeTargets(ThreeStepEpisode(/*terminated=*/true, false, 0), /*horizon=*/10, f, 0.5, 1, y);
  EXPECT_EQ(y, V({11, 17, 3}));
}

TEST(OracleTargetsTest, ValueAfterTheHorizonIsZero) {
  // truncated at H = 3: s_3 has t = 3 = H
  Vec y(3);
  EpisodeTargets(ThreeStepEpisode(false, /*truncated=*/true, 0), /*horizon=*/3, V({10, 20, 30, 99}),
                 0.5, 2, y);
  EXPECT_EQ(y, V({1 + 1 + 0.25 * 30, 2 + 1.5, 3}));
}

TEST(OracleTargetsTest, CutEpisodeBootstrapsFromTheLastState) {
  // a demonstration cut at t = 5 < H = 10, neither terminated nor at the horizon
  Vec y(3);
  EpisodeTargets(ThreeStepEpisode(false, false, /*t0=*/2), /*horizon=*/10, V({10, 20, 30, 8}), 0.5,
                 2, y);
  EXPECT_EQ(y, V({1 + 1 + 0.25 * 30, 2 + 1.5 + 0.25 * 8, 3 + 0.5 * 8}));
  // lookahead 0: Monte-Carlo, 0 after the end whatever f says
  EpisodeTargets(ThreeStepEpisode(false, false, 2), 10, V({10, 20, 30, 8}), 0.5, 0, y);
  EXPECT_EQ(y, V({2.75, 3.5, 3}));
}

TEST(OracleTargetsTest, ScheduleLookaheads) {
  const std::vector<int> schedule = TdScheduleLookaheads(49, 2);
  ASSERT_EQ(schedule.size(), 25u);
  EXPECT_EQ(schedule.front(), 49);
  EXPECT_EQ(schedule[1], 47);
  EXPECT_EQ(schedule.back(), 1);
  EXPECT_EQ(TdScheduleLookaheads(10, 3), (std::vector<int>{10, 7, 4, 1}));
  EXPECT_EQ(TdScheduleLookaheads(6, 4), (std::vector<int>{6, 2, 1}));
  EXPECT_EQ(TdScheduleLookaheads(1, 2), (std::vector<int>{1}));
}

// ------------------------------------------------------------------------------------------------
// a deterministic toy task: obs = (x), x_0 ~ U(-0.2, 0.5), x_{t+1} = x_t + 0.1; reward x_t + 1 per
// step; horizon 8; an episode terminates (absorbing) when x passes 0.95, else it is truncated at H.
// Its value is a function of (x, t) that the MC returns give exactly, with a kink at termination.

data::Demonstrations Toy(int episodes, uint64_t seed) {
  data::Demonstrations d;
  d.info.env_id = "Toy-v0";
  d.info.horizon = 8;
  d.info.obs_dim = 1;
  d.info.act_dim = 1;
  d.info.action_n = 2;
  Rng rng(seed);
  for (int e = 0; e < episodes; ++e) {
    data::Episode ep;
    ep.id = e;
    std::vector<double> xs{rng.Uniform(-0.2, 0.5)};
    std::vector<double> rs;
    bool terminated = false;
    while (static_cast<int>(rs.size()) < d.info.horizon && !terminated) {
      const double x = xs.back();
      rs.push_back(x + 1.0);
      xs.push_back(x + 0.1);
      terminated = xs.back() > 0.95;
    }
    const int T = static_cast<int>(rs.size());
    ep.observations = Eigen::Map<const Mat>(xs.data(), 1, T + 1);
    ep.rewards = Eigen::Map<const Vec>(rs.data(), T);
    ep.actions = Mat::Zero(1, T);
    ep.terminations.assign(T, 0);
    ep.truncations.assign(T, 0);
    if (terminated) ep.terminations.back() = 1;
    else ep.truncations.back() = 1;
    for (int j = 0; j <= T; ++j) ep.time_steps.push_back(j);
    d.episodes.push_back(ep);
  }
  return d;
}

OracleFitConfig SmallConfig(OracleFitMethod method) {
  OracleFitConfig c;
  c.method = method;
  c.discount = 0.9;
  c.hidden = 16;
  c.max_lookahead = 5;
  c.seed = 7;
  c.adam.learning_rate = 3e-3;
  return c;
}

TEST(OracleFitTest, EveryMethodLearnsTheToyValue) {
  const data::Demonstrations d = Toy(200, 1);
  for (OracleFitMethod m :
       {OracleFitMethod::kTdSchedule, OracleFitMethod::kTd0, OracleFitMethod::kMonteCarlo}) {
    OracleFitConfig c = SmallConfig(m);
    c.mc_epochs = 30;
    c.td_epochs = 10;
    c.adam.learning_rate = 1e-2;
    const OracleFitResult r = FitOracle(d, c);
    EXPECT_EQ(r.holdout_episodes.size(), 40u);
    EXPECT_EQ(r.train_episodes.size(), 160u);
    EXPECT_EQ(r.holdout_accuracy.episodes, 40);
    // the MC returns range over ~[0, 7]; their std is ~2
    EXPECT_GT(r.holdout_accuracy.return_std, 1.0) << EnumName(m);
    EXPECT_GT(r.holdout_accuracy.r2, 0.96) << EnumName(m);
    EXPECT_LT(r.holdout_accuracy.rmse, 0.4) << EnumName(m);
  }
}

// Without the time input the fitted V^e is a function of the state alone: the same x at other
// steps (before H) gives the same value, bit for bit, and the value after H is still 0.
TEST(OracleFitTest, WithoutTimeInputTheValueIgnoresTheStep) {
  OracleFitConfig c = SmallConfig(OracleFitMethod::kTdSchedule);
  c.time_input = false;
  const OracleFitResult r = FitOracle(Toy(200, 1), c);
  EXPECT_FALSE(r.oracle.time_input());
  Mat x(1, 4);
  x << 0.3, 0.3, 0.3, 0.3;
  IVec t(4);
  t << 0, 3, 7, 8;
  Vec v(4);
  r.oracle.Values(x, t, v);
  EXPECT_EQ(v(0), v(1));
  EXPECT_EQ(v(0), v(2));
  EXPECT_EQ(v(3), 0.0);
  // with the time input the step changes the value, and fits the toy better: its horizon of 8
  // cuts episodes, so its value does depend on t
  c.time_input = true;
  const OracleFitResult timed = FitOracle(Toy(200, 1), c);
  timed.oracle.Values(x, t, v);
  EXPECT_NE(v(0), v(2));
  EXPECT_LT(r.holdout_accuracy.r2 + 0.2, timed.holdout_accuracy.r2);
}

TEST(OracleFitTest, StagesFollowTheSchedule) {
  const data::Demonstrations d = Toy(20, 2);
  const OracleFitResult r = FitOracle(d, SmallConfig(OracleFitMethod::kTdSchedule));
  std::vector<std::string> names;
  for (const OracleStageLog& s : r.stages) names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{"mc", "td5", "td3", "td1"}));
  EXPECT_EQ(r.stages[0].epochs, 10);
  EXPECT_EQ(r.stages[1].epochs, 5);
  OracleFitConfig td0 = SmallConfig(OracleFitMethod::kTd0);
  td0.td0_stages = 3;
  EXPECT_EQ(FitOracle(d, td0).stages.size(), 3u);
}

TEST(OracleFitTest, SeededAndDeterministic) {
  const data::Demonstrations d = Toy(30, 3);
  OracleFitConfig c = SmallConfig(OracleFitMethod::kTdSchedule);
  const OracleFitResult a = FitOracle(d, c);
  const OracleFitResult b = FitOracle(d, c);
  EXPECT_EQ(a.oracle.net().params(), b.oracle.net().params());
  EXPECT_EQ(a.holdout_episodes, b.holdout_episodes);
  c.seed = 8;
  const OracleFitResult other = FitOracle(d, c);
  EXPECT_NE(a.oracle.net().params(), other.oracle.net().params());
  EXPECT_NE(a.holdout_episodes, other.holdout_episodes);
}

TEST(OracleFitTest, StandardisationUsesTheTrainingEpisodes) {
  const data::Demonstrations d = Toy(10, 4);
  OracleFitConfig c = SmallConfig(OracleFitMethod::kMonteCarlo);
  c.holdout_fraction = 0;
  c.mc_epochs = 1;
  const OracleFitResult r = FitOracle(d, c);
  // mean and population std of (x, t) over every s_0 .. s_T
  double n = 0, sx = 0, st = 0;
  for (const data::Episode& ep : d.episodes)
    for (int j = 0; j <= ep.length(); ++j) {
      n += 1;
      sx += ep.observations(0, j);
      st += j;
    }
  EXPECT_NEAR(r.oracle.input_mean()(0), sx / n, 1e-12);
  EXPECT_NEAR(r.oracle.input_mean()(1), st / n, 1e-12);
  double vt = 0;
  for (const data::Episode& ep : d.episodes)
    for (int j = 0; j <= ep.length(); ++j) vt += (j - st / n) * (j - st / n);
  EXPECT_NEAR(r.oracle.input_std()(1), std::sqrt(vt / n), 1e-12);
  EXPECT_TRUE(r.holdout_episodes.empty());
  EXPECT_EQ(r.holdout_accuracy.episodes, 0);
}

TEST(OracleFitTest, RejectsBadConfig) {
  const data::Demonstrations d = Toy(3, 5);
  OracleFitConfig c;
  c.discount = 1.5;
  EXPECT_THROW(FitOracle(d, c), Error);
  c = OracleFitConfig{};
  c.minibatch = 0;
  try {
    FitOracle(d, c);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("minibatch"));
  }
  EXPECT_THROW(ParseEnum<OracleFitMethod>("td2"), Error);
  EXPECT_THROW(FitOracle(Toy(1, 6), OracleFitConfig{}), Error);  // no episode left to hold out
  EXPECT_THROW(OracleFitConfig::FromJson(Json{{"epochs", 3}}, "cfg"), Error);
  try {  // a rule between keys: the message names the file and the rule
    OracleFitConfig::FromJson(Json{{"method", "mc"}, {"mc_epochs", 0}}, "cfg.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "cfg.json: method mc needs mc_epochs >= 1");
  }
  EXPECT_EQ(OracleFitConfig::FromJson(SmallConfig(OracleFitMethod::kTd0).ToJson(), "cfg").ToJson(),
            SmallConfig(OracleFitMethod::kTd0).ToJson());
}

// ------------------------------------------------------------------------------------------------
// accuracy by hand, with V^e = 0: rmse = sqrt(mean G^2), r2 = 1 - mean G^2 / var G

TEST(OracleAccuracyTest, ZeroOracleAgainstHandComputedReturns) {
  data::Demonstrations d = Toy(3, 9);
  d.episodes[0] = ThreeStepEpisode(true, false, 0);   // G = (2.75, 3.5, 3) at gamma 0.5
  d.episodes[0].id = 0;
  d.episodes[1] = ThreeStepEpisode(true, false, 0);
  d.episodes[1].id = 1;
  d.episodes[1].rewards = V({0, 0, 4});               // G = (1, 2, 4)
  // cut before its end (a coverage episode's max_steps): its return is not known, so it is left out
  d.episodes[2] = ThreeStepEpisode(false, false, 2);
  d.episodes[2].id = 2;
  d.episodes[2].rewards = V({100, 100, 100});
  const OracleAccuracy acc = EvaluateOracle(ZeroOracle(1), d, {}, 0.5, /*bins=*/4);
  EXPECT_EQ(acc.episodes, 2);
  EXPECT_EQ(acc.cut_episodes, 1);
  EXPECT_EQ(acc.ToJson().at("cut_episodes"), 1);
  EXPECT_FALSE(EvaluateOracle(ZeroOracle(1), d, {0, 1}, 0.5).ToJson().contains("cut_episodes"));
  // truncated before the horizon (t = 5 < H = 8): its value after the end is not known either
  d.episodes[2].truncations.back() = 1;
  EXPECT_EQ(EvaluateOracle(ZeroOracle(1), d, {}, 0.5).cut_episodes, 1);
  const double g[6] = {2.75, 3.5, 3, 1, 2, 4};
  double mean = 0, sq = 0, var = 0;
  for (double x : g) mean += x / 6;
  for (double x : g) sq += x * x / 6;
  for (double x : g) var += (x - mean) * (x - mean) / 6;
  EXPECT_EQ(acc.states, 6);
  EXPECT_NEAR(acc.rmse, std::sqrt(sq), 1e-12);
  EXPECT_NEAR(acc.mae, mean, 1e-12);
  EXPECT_NEAR(acc.r2, 1 - sq / var, 1e-12);
  EXPECT_NEAR(acc.return_mean, mean, 1e-12);
  // bins of t over [0, 8): edges 0, 2, 4, 6, 8; t = 0, 1 in bin 0, t = 2 in bin 1
  EXPECT_EQ(acc.bin_edges, (std::vector<int>{0, 2, 4, 6, 8}));
  EXPECT_EQ(acc.bin_states, (std::vector<int64_t>{4, 2, 0, 0}));
  EXPECT_NEAR(acc.bin_rmse[1], std::sqrt((3.0 * 3 + 4.0 * 4) / 2), 1e-12);
}

}  // namespace
}  // namespace thor::algos
