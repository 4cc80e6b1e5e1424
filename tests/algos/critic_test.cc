#include "thor/algos/critic.h"

#include <gtest/gtest.h>

#include <cmath>

#include "testing/grad_check.h"

namespace thor::algos {
namespace {

constexpr int kHorizon = 100;

// Observations N(0, 1) and steps j mod H, as features [obs; t / H].
Mat MakeFeatures(const Critic& critic, Rng& rng, Index n) {
  Mat obs(2, n);
  IVec t(n);
  for (Index j = 0; j < n; ++j) {
    obs(0, j) = rng.Normal();
    obs(1, j) = rng.Normal();
    t[j] = int(j % kHorizon);
  }
  Mat f;
  critic.Features(obs, t, &f);
  return f;
}

// Parameters with every bias non-zero, so that a penalty that skips the biases shows.
Vec ParamsWithBiases(const Critic& critic, Rng& rng) {
  Vec p = critic.net().params();
  for (int l = 0; l < critic.net().num_layers(); ++l)
    for (Index i = critic.net().bias_offset(l); i < critic.net().bias_offset(l) + critic.net().sizes()[l + 1]; ++i)
      p[i] = rng.Uniform(0.2, 0.6);
  return p;
}

TEST(CriticTest, FeaturesAreTheObservationAndTOverH) {
  Critic critic(2, {16}, nn::Activation::kTanh, kHorizon, CriticOptions{});
  Mat obs(2, 3);
  obs << 1, 2, 3, 4, 5, 6;
  IVec t(3);
  t << 0, 50, 99;
  Mat f;
  critic.Features(obs, t, &f);
  ASSERT_EQ(f.rows(), 3);
  EXPECT_EQ(f.topRows(2), obs);
  EXPECT_EQ(f(2, 0), 0.0);
  EXPECT_EQ(f(2, 1), 0.5);
  EXPECT_EQ(f(2, 2), 0.99);
}

TEST(CriticTest, InitIsPlainGlorotWithoutThePolicysOutputScaling) {
  Critic critic(2, {64, 64}, nn::Activation::kTanh, kHorizon, CriticOptions{});
  Rng rng(7), same(7);
  critic.Init(rng);
  // the same draws as an unscaled Glorot init
  nn::Mlp glorot(3, {64, 64}, 1, nn::Activation::kTanh);
  glorot.InitGlorot(same, /*output_scale=*/1.0);
  EXPECT_EQ(critic.net().params(), glorot.params());
  // output layer 64 -> 1: U(-s, s) with s = sqrt(6 / 65), so the largest of 64 draws is near s, not s / 10
  const int out = critic.net().num_layers() - 1;
  const double s = std::sqrt(6.0 / 65.0);
  const double max_w = critic.net().W(out).cwiseAbs().maxCoeff();
  EXPECT_LE(max_w, s);
  EXPECT_GT(max_w, 0.8 * s);
  EXPECT_EQ(critic.net().b(out)[0], 0.0);
  // the option keeps the scaled init
  CriticOptions scaled;
  scaled.output_scale = 0.1;
  Critic small(2, {64, 64}, nn::Activation::kTanh, kHorizon, scaled);
  Rng rng2(7);
  small.Init(rng2);
  EXPECT_NEAR(small.net().W(out).cwiseAbs().maxCoeff(), 0.1 * max_w, 1e-15);
  EXPECT_EQ(small.net().W(0), critic.net().W(0));
}

TEST(CriticTest, LossPenalisesEveryParameterBiasesIncluded) {
  CriticOptions options;
  options.l2 = 1e-3;
  Critic critic(2, {8}, nn::Activation::kTanh, kHorizon, options);
  CriticOptions no_l2 = options;
  no_l2.l2 = 0.0;
  Critic plain(2, {8}, nn::Activation::kTanh, kHorizon, no_l2);
  Rng rng(11);
  critic.Init(rng);
  const Mat f = MakeFeatures(critic, rng, 40);
  const Vec p = ParamsWithBiases(critic, rng);
  Vec y(f.cols());
  for (Index j = 0; j < y.size(); ++j) y[j] = rng.Normal();
  // value: MSE + l2 * |p|^2 over all parameters
  Vec g(p.size()), g_plain(p.size());
  const double loss = critic.Loss(f, y, p, g);
  const double mse = plain.Loss(f, y, p, g_plain);
  Vec pred(f.cols());
  critic.Predict(f, pred);
  EXPECT_NEAR(mse, (pred - y).squaredNorm() / double(f.cols()), 1e-14);
  EXPECT_NEAR(loss, mse + 1e-3 * p.squaredNorm(), 1e-14);
  // gradient: the penalty adds 2 l2 p on every entry, on the biases too
  for (int l = 0; l < critic.net().num_layers(); ++l) {
    const Index b0 = critic.net().bias_offset(l);
    for (Index i = b0; i < b0 + critic.net().sizes()[l + 1]; ++i)
      EXPECT_NEAR(g[i] - g_plain[i], 2e-3 * p[i], 1e-15) << "bias entry " << i;
  }
  EXPECT_LT((g - g_plain - 2e-3 * p).cwiseAbs().maxCoeff(), 1e-15);
  // and agrees with central differences of the loss
  auto f_loss = [&](const Vec& q) {
    Vec unused(q.size());
    return critic.Loss(f, y, q, unused);
  };
  critic.Loss(f, y, p, g);
  testing::ExpectGradientsClose(g, testing::FiniteDifferenceGradient(f_loss, p), 1e-6);
}

TEST(CriticTest, FitMixesTargetsStartsFromTheFullObjectiveAndLowersIt) {
  Rng rng(3);
  Critic critic(2, {16}, nn::Activation::kTanh, kHorizon, CriticOptions{});
  critic.Init(rng);
  const Mat f = MakeFeatures(critic, rng, 300);
  critic.set_params(ParamsWithBiases(critic, rng));
  const Vec p0 = critic.net().params();
  const Vec target = (f.row(0).array().sin() + f.row(2).array()).matrix().transpose();
  Vec current(f.cols());
  critic.Predict(f, current);
  // the objective at the warm start: MSE to 0.1 target + 0.9 current, plus l2 |params|^2
  const Vec mixed = 0.1 * target + 0.9 * current;
  const CriticFitSummary s = critic.Fit(f, target, current);
  EXPECT_NEAR(s.loss_before, (current - mixed).squaredNorm() / double(f.cols()) + 1e-3 * p0.squaredNorm(), 1e-12);
  EXPECT_LT(s.loss_after, 0.5 * s.loss_before);
  EXPECT_EQ(s.iterations, 25);
  // the network holds the fitted parameters, whose objective is loss_after
  Vec g(p0.size());
  const Vec fitted = critic.net().params();
  EXPECT_NEAR(critic.Loss(f, mixed, fitted, g), s.loss_after, 1e-12);
}

TEST(CriticTest, FitIsDeterministic) {
  auto fit = [] {
    Rng rng(5);
    Critic critic(2, {16}, nn::Activation::kTanh, kHorizon, CriticOptions{});
    critic.Init(rng);
    const Mat f = MakeFeatures(critic, rng, 200);
    Vec current(f.cols());
    critic.Predict(f, current);
    const Vec target = f.row(1).transpose();
    critic.Fit(f, target, current);
    return Vec(critic.net().params());
  };
  EXPECT_EQ(fit(), fit());
}

// Fit takes the loss's gradient only at the steps L-BFGS accepts, backpropagating each piece's own
// forward pass; the result must be the parameters of L-BFGS on the joint value and gradient bit for
// bit, on a batch in pieces (a gradient from another piece's activations would differ) and in both
// precisions.
TEST(CriticTest, FitDifferentiatesOnlyAcceptedStepsAndEqualsTheJointObjectiveBitForBit) {
  for (const nn::Precision precision : {nn::Precision::kFloat64, nn::Precision::kFloat32}) {
    Rng rng(11);
    Critic critic(2, {16, 16}, nn::Activation::kTanh, kHorizon, CriticOptions{});
    critic.set_precision(precision);
    critic.Init(rng);
    const Mat all = MakeFeatures(critic, rng, 500);
    const std::vector<Mat> pieces = {all.leftCols(200), all.rightCols(300)};
    std::vector<Vec> targets, current;
    for (const Mat& f : pieces) {
      targets.push_back((f.row(0).array().sin() + 3 * f.row(2).array()).matrix().transpose());
      current.emplace_back(f.cols());
      critic.Predict(f, current.back());
    }
    Critic joint = critic;
    CopySum sum(&SerialComm(), 2);
    const CriticFitSummary s = critic.Fit(pieces, targets, current, &sum);
    // the reference: the joint loss and gradient at every trial point
    std::vector<Vec> mixed;
    for (size_t c = 0; c < pieces.size(); ++c) mixed.push_back(0.1 * targets[c] + 0.9 * current[c]);
    nn::Objective loss = [&](const Eigen::Ref<const Vec>& p, Eigen::Ref<Vec> g) {
      return joint.Loss(pieces, mixed, p, g, &sum);
    };
    Vec p = joint.net().params();
    nn::LbfgsOptions lo;
    lo.max_iters = CriticOptions{}.lbfgs_iters;
    const nn::LbfgsSummary ref = nn::Lbfgs(loss, p, lo);
    EXPECT_EQ(critic.net().params(), p) << EnumName(precision);
    EXPECT_EQ(s.loss_after, ref.final_value);
    EXPECT_EQ(s.evaluations, ref.evaluations);
    // a gradient at the start and at each accepted step, none at the rejected trial points
    EXPECT_EQ(s.gradients, s.iterations + 1);
    EXPECT_GT(s.evaluations, s.gradients) << "no step was rejected: the test checks nothing of the split";
  }
}

CriticOptions Standardized() {
  CriticOptions o;
  o.standardize = true;
  return o;
}

// Explained variance of predictions b of targets y.
double ExplainedVariance(const Vec& y, const Vec& b) {
  const auto centred = [](const Vec& v) { return Vec(v.array() - v.mean()); };
  return 1.0 - centred(y - b).squaredNorm() / centred(y).squaredNorm();
}

// A standardised fit does not depend on the targets' units: a critic predicting a * b + c, fitted to
// a * y + c, ends predicting a * (the fit of b to y) + c. The reference loss is not so: its weight
// decay weighs against an MSE a^2 times smaller.
TEST(CriticTest, StandardizedFitIsTheSameInAnyUnitsOfTheTargets) {
  constexpr double a = 1e-3, c = 0.25;
  for (const bool standardize : {true, false}) {
    CriticOptions options;
    options.standardize = standardize;
    Rng rng(13);
    Critic unit(2, {16}, nn::Activation::kTanh, kHorizon, options);
    unit.Init(rng);
    const Mat f = MakeFeatures(unit, rng, 300);
    const Vec y = (f.row(0).array().sin() + f.row(2).array()).matrix().transpose();
    // the same network in the other units: its output layer times a, plus c
    Critic scaled = unit;
    Vec p = unit.net().params();
    const int out = unit.net().num_layers() - 1;
    const Index w = unit.net().weight_offset(out), b = unit.net().bias_offset(out);
    p.segment(w, b - w) *= a;
    p[b] = a * p[b] + c;
    scaled.set_params(p);
    Vec current_unit(f.cols()), current_scaled(f.cols());
    unit.Predict(f, current_unit);
    scaled.Predict(f, current_scaled);
    ASSERT_LT((current_scaled - (a * current_unit.array() + c).matrix()).cwiseAbs().maxCoeff(), 1e-12);
    unit.Fit(f, y, current_unit);
    scaled.Fit(f, (a * y.array() + c).matrix(), current_scaled);
    Vec after_unit(f.cols()), after_scaled(f.cols());
    unit.Predict(f, after_unit);
    scaled.Predict(f, after_scaled);
    const double gap = ((after_scaled.array() - c) / a - after_unit.array()).cwiseAbs().maxCoeff();
    if (standardize) {
      EXPECT_LT(gap, 1e-6);
    } else {
      EXPECT_GT(gap, 0.1) << "the reference fit came out unit-free: the test cannot tell the two apart";
    }
  }
}

// The sparse tasks' case: targets of order 1e-2 refitted every iteration with the reference's mix and
// weight decay. The reference critic decays to a constant (explained variance 0). Standardised and
// started with a small output layer, it fits them: a plain Glorot output (order 1) would still be
// 0.9^40 of its initial noise here, as each fit's target is 0.9 of the last prediction.
TEST(CriticTest, StandardizedFitKeepsACriticOfSmallTargetsAlive) {
  for (const bool standardize : {false, true}) {
    CriticOptions options;
    options.standardize = standardize;
    options.output_scale = standardize ? 0.01 : 1.0;
    Rng rng(17);
    Critic critic(2, {16, 16}, nn::Activation::kTanh, kHorizon, options);
    critic.Init(rng);
    const Mat f = MakeFeatures(critic, rng, 400);
    const Vec y = 0.01 * (f.row(0).array().sin() + f.row(2).array()).matrix().transpose();
    Vec current(f.cols());
    for (int fit = 0; fit < 40; ++fit) {
      critic.Predict(f, current);
      critic.Fit(f, y, current);
    }
    critic.Predict(f, current);
    const double ev = ExplainedVariance(y, current);
    Vec centred = current.array() - current.mean();
    if (standardize) {
      EXPECT_GT(ev, 0.9);
    } else {
      EXPECT_LT(std::abs(ev), 0.05) << "the reference critic did not decay: the test shows nothing";
      EXPECT_LT(centred.cwiseAbs().maxCoeff(), 1e-4);
    }
  }
}

// Constant targets have no scale: the fit keeps std 1 and stays finite.
TEST(CriticTest, StandardizedFitOfConstantTargetsStaysFinite) {
  Rng rng(19);
  Critic critic(2, {8}, nn::Activation::kTanh, kHorizon, Standardized());
  critic.Init(rng);
  Vec p = critic.net().params();
  const int out = critic.net().num_layers() - 1;
  p.segment(critic.net().weight_offset(out), critic.net().bias_offset(out) + 1 - critic.net().weight_offset(out))
      .setZero();
  critic.set_params(p);
  const Mat f = MakeFeatures(critic, rng, 50);
  const Vec zeros = Vec::Zero(f.cols());
  const CriticFitSummary s = critic.Fit(f, zeros, zeros);
  EXPECT_EQ(s.target_mean, 0.0);
  EXPECT_EQ(s.target_std, 1.0);
  EXPECT_TRUE(critic.net().params().allFinite());
}

}  // namespace
}  // namespace thor::algos
