#include "thor/nn/optim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>


namespace thor::nn {
namespace {

TEST(ConjugateGradientTest, TwoByTwoByHandAndExactInNSteps) {
  // A = [[4, 1], [1, 3]], b = (1, 2): x = (1/11, 7/11); CG is exact after 2 iterations
  Mat A(2, 2);
  A << 4, 1, 1, 3;
  Vec b(2);
  b << 1, 2;
  LinearOperator apply = [&](const Eigen::Ref<const Vec>& v, Eigen::Ref<Vec> y) { y.noalias() = A * v; };
  CgWorkspace ws;
  Vec x(2);
  // one iteration: x1 = (b'b / b'Ab) b = (5 / 20) b
  CgSummary one = ConjugateGradient(apply, b, 1, 0.0, x, &ws);
  EXPECT_EQ(one.iterations, 1);
  EXPECT_NEAR(x[0], 0.25, 1e-15);
  EXPECT_NEAR(x[1], 0.5, 1e-15);
  CgSummary two = ConjugateGradient(apply, b, 10, 1e-20, x, &ws);
  EXPECT_EQ(two.iterations, 2);
  EXPECT_NEAR(x[0], 1.0 / 11, 1e-14);
  EXPECT_NEAR(x[1], 7.0 / 11, 1e-14);
  EXPECT_NEAR(two.initial_residual, std::sqrt(5.0), 1e-15);
  EXPECT_LT(two.final_residual, 1e-10);
}

TEST(LineSearchTest, HandComputedBacktracking) {
  // f(x) = (x - 1)^2 from x = 0 with full step 4: f(4) = 9 (worse), f(2) = 1 (improvement 0, rejected),
  // f(1) = 0: improvement 1, expected rate 2 -> expected 2 * 0.25 = 0.5, ratio 2 > 0.1: accepted at 1/4
  auto f = [](const Eigen::Ref<const Vec>& x) { return (x[0] - 1) * (x[0] - 1); };
  Vec x = Vec::Zero(1), step = Vec::Constant(1, 4.0), x_new(1);
  LineSearchResult r = BacktrackingLineSearch(f, x, 1.0, step, 2.0, 10, 0.1, x_new);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.step_fraction, 0.25);
  EXPECT_EQ(r.evaluations, 3);
  EXPECT_EQ(r.improvement, 1.0);
  EXPECT_EQ(r.expected, 0.5);
  EXPECT_EQ(x_new[0], 1.0);
  // a large accept ratio rejects every fraction: f(4/2^i) improvements 0, 1, 0.75, 0.4375, ... each
  // below ratio 100 of the expected -> the old parameters are kept
  r = BacktrackingLineSearch(f, x, 1.0, step, 0.01, 10, 1e4, x_new);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.step_fraction, 0.0);
  EXPECT_EQ(r.evaluations, 10);
  EXPECT_EQ(x_new[0], 0.0);
}

// Rosenbrock's function at x, its gradient written to g.
double Rosenbrock(const Eigen::Ref<const Vec>& x, Eigen::Ref<Vec> g) {
  const double a = 1 - x[0], b = x[1] - x[0] * x[0];
  g[0] = -2 * a - 400 * x[0] * b;
  g[1] = 200 * b;
  return a * a + 100 * b * b;
}

TEST(LbfgsTest, MinimisesRosenbrockAndAQuadratic) {
  Objective rosen = Rosenbrock;
  Vec x(2);
  x << -1.2, 1.0;
  LbfgsOptions options;
  options.max_iters = 200;
  LbfgsSummary s = Lbfgs(rosen, x, options);
  EXPECT_NEAR(x[0], 1.0, 1e-5);
  EXPECT_NEAR(x[1], 1.0, 1e-5);
  EXPECT_LT(s.final_value, 1e-10);
  EXPECT_DOUBLE_EQ(s.initial_value, 24.2);
  // on a 5-d quadratic, L-BFGS with memory >= 5 and exact-ish steps converges in few iterations
  Vec d(5);
  d << 1, 2, 3, 4, 5;
  Objective quad = [&](const Eigen::Ref<const Vec>& z, Eigen::Ref<Vec> g) {
    g = d.asDiagonal() * (z - Vec::Ones(5));
    return 0.5 * (z - Vec::Ones(5)).dot(g);
  };
  Vec z = Vec::Zero(5);
  options.max_iters = 25;
  Lbfgs(quad, z, options);
  EXPECT_LT((z - Vec::Ones(5)).norm(), 1e-6);
}

// Rosenbrock as a Differentiable that checks each gradient is asked at the last value's point.
class CountingRosenbrock final : public Differentiable {
 public:
  double Value(const Eigen::Ref<const Vec>& x) override {
    last_ = x;
    ++values;
    return Rosenbrock(x, unused_);
  }
  void Gradient(Eigen::Ref<Vec> g) override {
    ++gradients;
    Rosenbrock(last_, g);
  }
  int values = 0, gradients = 0;

 private:
  Vec last_, unused_ = Vec(2);
};

TEST(LbfgsTest, TakesGradientsOnlyAtAcceptedStepsAndMatchesTheJointObjective) {
  CountingRosenbrock split;
  Vec x(2);
  x << -1.2, 1.0;
  LbfgsOptions options;
  options.max_iters = 200;
  const LbfgsSummary s = Lbfgs(split, x, options);
  EXPECT_EQ(s.evaluations, split.values);
  EXPECT_EQ(s.gradients, split.gradients);
  EXPECT_EQ(s.gradients, s.iterations + 1);
  EXPECT_GT(s.evaluations, s.gradients);  // Rosenbrock's valley rejects first steps (56 values, 47 gradients)
  // the same iterates as with value and gradient computed together at every point
  Objective joint = Rosenbrock;
  Vec y(2);
  y << -1.2, 1.0;
  const LbfgsSummary r = Lbfgs(joint, y, options);
  EXPECT_EQ(x, y);
  EXPECT_EQ(s.evaluations, r.evaluations);
  EXPECT_EQ(s.iterations, r.iterations);
  EXPECT_EQ(r.gradients, r.iterations + 1);
}

// -H g from the dense BFGS inverse update over `pairs` (oldest first), H0 = (s'y / y'y) I of the newest:
// H <- (I - rho y s')' H (I - rho y s') + rho s s', the formula the two-loop recursion evaluates.
Vec DenseLbfgsDirection(const std::vector<std::pair<Vec, Vec>>& pairs, const Vec& g) {
  const Index n = g.size();
  const Vec& s_new = pairs.back().first;
  const Vec& y_new = pairs.back().second;
  Mat h = Mat::Identity(n, n) * (s_new.dot(y_new) / y_new.squaredNorm());
  for (const auto& [s, y] : pairs) {
    const double rho = 1.0 / s.dot(y);
    const Mat v = Mat::Identity(n, n) - rho * y * s.transpose();
    h = v.transpose() * h * v + rho * s * s.transpose();
  }
  return -h * g;
}

Vec Vec3(double a, double b, double c) {
  Vec v(3);
  v << a, b, c;
  return v;
}

TEST(LbfgsMemoryTest, TwoLoopMatchesTheDenseUpdateAndARejectedPairChangesNothing) {
  const Vec s1 = Vec3(1.0, 0.2, -0.3), y1 = Vec3(2.0, 0.1, -0.5);
  const Vec s2 = Vec3(-0.4, 1.0, 0.6), y2 = Vec3(-0.3, 3.0, 1.1);
  const Vec s3 = Vec3(0.5, -0.2, 1.0), y3 = Vec3(0.7, -0.1, 4.0);
  const Vec bad_s = Vec3(1.0, 1.0, 0.0), bad_y = Vec3(-1.0, 0.5, 0.2);  // s'y = -0.5 < 0
  const Vec g = Vec3(0.3, -1.2, 0.8);
  LbfgsMemory memory(/*memory=*/2, /*n=*/3);
  Vec d(3);
  // empty: steepest descent
  memory.Direction(g, d);
  EXPECT_EQ(d, -g);
  ASSERT_TRUE(memory.Push(s1, y1));
  ASSERT_TRUE(memory.Push(s2, y2));
  EXPECT_EQ(memory.size(), 2);
  memory.Direction(g, d);
  const Vec full = DenseLbfgsDirection({{s1, y1}, {s2, y2}}, g);
  EXPECT_LT((d - full).norm(), 1e-12 * full.norm());
  EXPECT_GT((d - (-g)).norm(), 0.1);  // the pairs do change the direction
  // a pair with negative curvature is refused and leaves the full buffer as it was
  EXPECT_FALSE(memory.Push(bad_s, bad_y));
  EXPECT_EQ(memory.size(), 2);
  memory.Direction(g, d);
  EXPECT_LT((d - full).norm(), 1e-12 * full.norm()) << "rejected pair changed the memory: " << d.transpose();
  // an accepted pair replaces the oldest
  ASSERT_TRUE(memory.Push(s3, y3));
  memory.Direction(g, d);
  const Vec newest = DenseLbfgsDirection({{s2, y2}, {s3, y3}}, g);
  EXPECT_LT((d - newest).norm(), 1e-12 * newest.norm());
}

}  // namespace
}  // namespace thor::nn
