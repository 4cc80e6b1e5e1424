#include "thor/nn/adam.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace thor::nn {
namespace {

TEST(AdamTest, FirstStepMovesEachParameterByTheLearningRate) {
  // at t = 1 the bias-corrected step is lr * g / (|g| + eps): 0.1 * 0.5 / (0.5 + 1e-8) etc.
  Adam adam(2, {.learning_rate = 0.1, .beta1 = 0.9, .beta2 = 0.999, .epsilon = 1e-8});
  Vec p(2);
  p << 1.0, -2.0;
  Vec g(2);
  g << 0.5, -1.0;
  adam.Step(g, p);
  EXPECT_DOUBLE_EQ(p(0), 1.0 - 0.1 * 0.5 / (0.5 + 1e-8));
  EXPECT_DOUBLE_EQ(p(1), -2.0 + 0.1 * 1.0 / (1.0 + 1e-8));
  EXPECT_DOUBLE_EQ(adam.first_moment()(0), 0.05);
  EXPECT_DOUBLE_EQ(adam.second_moment()(1), 0.001);
  EXPECT_EQ(adam.step_count(), 1);
}

TEST(AdamTest, ThreeStepsAgainstHandComputedValues) {
  // step 2 by hand, gradient (0.2, 0): m = (0.065, -0.09), v = (0.00028975, 0.000999),
  // m^ = m / 0.19, v^ = v / 0.001999, p0 = 0.900000002 - 0.1 * 0.3421053 / (0.3807195 + 1e-8).
  Adam adam(2, {.learning_rate = 0.1, .beta1 = 0.9, .beta2 = 0.999, .epsilon = 1e-8});
  Vec p(2);
  p << 1.0, -2.0;
  const double grads[3][2] = {{0.5, -1.0}, {0.2, 0.0}, {-0.3, 0.4}};
  const double expected[3][2] = {{0.900000002, -1.900000001},
                                 {0.8101424839029282, -1.8329941765341886},
                                 {0.7805871509237353, -1.8086551314269037}};
  for (int t = 0; t < 3; ++t) {
    Vec g(2);
    g << grads[t][0], grads[t][1];
    adam.Step(g, p);
    EXPECT_NEAR(p(0), expected[t][0], 1e-14) << "step " << t + 1;
    EXPECT_NEAR(p(1), expected[t][1], 1e-14) << "step " << t + 1;
  }
  EXPECT_NEAR(adam.first_moment()(0), 0.0285, 1e-15);
  EXPECT_NEAR(adam.second_moment()(1), 0.001158001, 1e-15);
}

TEST(AdamTest, ResetRestartsTheBiasCorrection) {
  Adam adam(1, {.learning_rate = 0.01});
  Vec p = Vec::Constant(1, 3.0);
  const Vec g = Vec::Constant(1, -2.0);
  adam.Step(g, p);
  adam.Step(g, p);
  adam.Reset();
  EXPECT_EQ(adam.step_count(), 0);
  const double before = p(0);
  adam.Step(g, p);
  EXPECT_DOUBLE_EQ(p(0), before + 0.01 * 2.0 / (2.0 + 1e-8));
}

TEST(AdamTest, MinimisesAQuadratic) {
  // f(x) = 0.5 * sum_i c_i (x_i - x*_i)^2, badly scaled
  Vec c(3), target(3);
  c << 100.0, 1.0, 0.01;
  target << 1.0, -2.0, 0.5;
  Adam adam(3, {.learning_rate = 0.05});
  Vec x = Vec::Zero(3);
  for (int i = 0; i < 5000; ++i) {
    const Vec g = c.cwiseProduct(x - target);
    adam.Step(g, x);
  }
  EXPECT_LT((x - target).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(AdamTest, ValidateNamesTheBadField) {
  std::string error;
  EXPECT_TRUE(AdamConfig{}.Validate(&error));
  EXPECT_FALSE((AdamConfig{.learning_rate = 0}).Validate(&error));
  EXPECT_NE(error.find("learning_rate"), std::string::npos);
  EXPECT_FALSE((AdamConfig{.beta1 = 1.0}).Validate(&error));
  EXPECT_NE(error.find("beta1"), std::string::npos);
  EXPECT_FALSE((AdamConfig{.beta2 = -0.1}).Validate(&error));
  EXPECT_NE(error.find("beta2"), std::string::npos);
  EXPECT_FALSE((AdamConfig{.epsilon = 0}).Validate(&error));
  EXPECT_NE(error.find("epsilon"), std::string::npos);
}

}  // namespace
}  // namespace thor::nn
