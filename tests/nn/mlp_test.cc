#include "thor/nn/mlp.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <tuple>
#include <vector>

#include "testing/grad_check.h"
#include "thor/core/error.h"
#include "thor/core/product_blocking.h"

namespace thor::nn {
namespace {

using testing::ExpectGradientsClose;
using testing::FiniteDifferenceGradient;

Mat RandomMat(Rng& rng, Index r, Index c) {
  Mat m(r, c);
  for (Index j = 0; j < c; ++j)
    for (Index i = 0; i < r; ++i) m(i, j) = rng.Normal();
  return m;
}

TEST(MlpTest, LayoutAndHandComputedForward) {
  Mlp mlp(/*in_dim=*/2, {2}, /*out_dim=*/1);
  ASSERT_EQ(mlp.num_params(), 2 * 2 + 2 + 1 * 2 + 1);
  Vec p(9);
  // W1 column-major [[1, 2], [3, 4]] -> 1, 3, 2, 4; b1 = (0.5, -0.5); W2 = (1, -2); b2 = 0.25
  p << 1, 3, 2, 4, 0.5, -0.5, 1, -2, 0.25;
  mlp.set_params(p);
  Mat x(2, 1);
  x << 0.1, -0.2;
  const Mat y = mlp.Predict(x);
  const double h0 = std::tanh(1 * 0.1 + 2 * -0.2 + 0.5);
  const double h1 = std::tanh(3 * 0.1 + 4 * -0.2 - 0.5);
  EXPECT_DOUBLE_EQ(y(0, 0), h0 - 2 * h1 + 0.25);
}

TEST(MlpTest, GlorotInitScalesOutputAndZeroesBiases) {
  Mlp mlp(4, {64, 64}, 3);
  Rng rng(7);
  mlp.InitGlorot(rng, 0.1);
  for (int l = 0; l < mlp.num_layers(); ++l) {
    EXPECT_EQ(mlp.b(l).norm(), 0.0);
    const double s = std::sqrt(6.0 / (mlp.sizes()[l] + mlp.sizes()[l + 1])) * (l == 2 ? 0.1 : 1.0);
    EXPECT_LE(mlp.W(l).cwiseAbs().maxCoeff(), s);
    EXPECT_GT(mlp.W(l).cwiseAbs().maxCoeff(), 0.9 * s);
  }
}

// Hidden sizes {5, 4} run every layer through Eigen; {8, 16} run the hidden layers through the
// dense kernels (row counts that are multiples of 8), the output layer through Eigen.
class MlpGradTest : public ::testing::TestWithParam<std::tuple<Activation, std::vector<int>>> {
 protected:
  Activation Act() const { return std::get<0>(GetParam()); }
  std::vector<int> Hidden() const { return std::get<1>(GetParam()); }
};

TEST_P(MlpGradTest, BackwardMatchesFiniteDifferences) {
  Rng rng(1);
  Mlp mlp(3, Hidden(), 2, Act());
  mlp.InitGlorot(rng, 1.0);
  Vec perturbed = mlp.params();
  for (Index i = 0; i < mlp.num_params(); ++i) perturbed[i] += 0.1 * rng.Normal();
  mlp.set_params(perturbed);
  const Mat x = RandomMat(rng, 3, 6);
  const Mat w = RandomMat(rng, 2, 6);
  auto f = [&](const Vec& p) {
    Mlp m = mlp;
    m.set_params(p);
    return (m.Predict(x).array() * w.array()).sum();
  };
  MlpWorkspace ws;
  mlp.Forward(x, &ws);
  Vec g(mlp.num_params());
  Mat gx;
  mlp.Backward(x, &ws, w, g, &gx);
  ExpectGradientsClose(g, FiniteDifferenceGradient(f, mlp.params()), 1e-6);

  // input gradient
  auto fx = [&](const Vec& xv) {
    Mat xm = Eigen::Map<const Mat>(xv.data(), 3, 6);
    return (mlp.Predict(xm).array() * w.array()).sum();
  };
  const Vec xv = Eigen::Map<const Vec>(x.data(), x.size());
  ExpectGradientsClose(Eigen::Map<const Vec>(gx.data(), gx.size()), FiniteDifferenceGradient(fx, xv),
                       1e-6);
}

TEST_P(MlpGradTest, JvpMatchesFiniteDifferencesAndIsAdjointOfBackward) {
  Rng rng(2);
  Mlp mlp(3, Hidden(), 2, Act());
  mlp.InitGlorot(rng, 1.0);
  const Mat x = RandomMat(rng, 3, 6);
  Vec v(mlp.num_params());
  for (Index i = 0; i < v.size(); ++i) v[i] = rng.Normal();
  MlpWorkspace ws;
  mlp.Forward(x, &ws);
  Mat jv(2, 6);
  mlp.Jvp(x, &ws, v, jv);
  // directional derivative by central differences
  const double h = 1e-6;
  Mlp mp = mlp, mm = mlp;
  mp.set_params(mlp.params() + h * v);
  mm.set_params(mlp.params() - h * v);
  const Mat fd = (mp.Predict(x) - mm.Predict(x)) / (2 * h);
  ExpectGradientsClose(Eigen::Map<const Vec>(jv.data(), jv.size()), Eigen::Map<const Vec>(fd.data(), fd.size()),
                       1e-6);
  // <J v, w> = <v, J^T w>
  const Mat w = RandomMat(rng, 2, 6);
  Vec jtw(mlp.num_params());
  mlp.Backward(x, &ws, w, jtw);
  EXPECT_NEAR((jv.array() * w.array()).sum(), v.dot(jtw), 1e-10 * jtw.norm() * v.norm());
}

INSTANTIATE_TEST_SUITE_P(ActivationsAndSizes, MlpGradTest,
                         ::testing::Combine(::testing::Values(Activation::kTanh, Activation::kRelu),
                                            ::testing::Values(std::vector<int>{5, 4}, std::vector<int>{8, 16})));

TEST(MlpTest, LargeBatchesAgreeWithPiecewiseEvaluation) {
  // batches wider than the internal block size (256) must give the same numbers as small pieces
  Rng rng(4);
  Mlp mlp(3, {7, 5}, 2);
  mlp.InitGlorot(rng, 1.0);
  const Index n = 600;
  const Mat x = RandomMat(rng, 3, n), w = RandomMat(rng, 2, n);
  Vec v(mlp.num_params());
  for (Index i = 0; i < v.size(); ++i) v[i] = rng.Normal();
  MlpWorkspace ws;
  mlp.Forward(x, &ws);
  const Mat y = ws.output();
  Vec g(mlp.num_params());
  Mat gx;
  mlp.Backward(x, &ws, w, g, &gx);
  Mat jv(2, n);
  mlp.Jvp(x, &ws, v, jv);
  Vec g_sum = Vec::Zero(mlp.num_params());
  for (Index c = 0; c < n; c += 100) {
    const Mat xc = x.middleCols(c, 100);
    MlpWorkspace wc;
    mlp.Forward(xc, &wc);
    EXPECT_LT((wc.output() - y.middleCols(c, 100)).cwiseAbs().maxCoeff(), 1e-14);
    Vec gc(mlp.num_params());
    Mat gxc;
    mlp.Backward(xc, &wc, w.middleCols(c, 100), gc, &gxc);
    g_sum += gc;
    EXPECT_LT((gxc - gx.middleCols(c, 100)).cwiseAbs().maxCoeff(), 1e-13);
    Mat jc(2, 100);
    mlp.Jvp(xc, &wc, v, jc);
    EXPECT_LT((jc - jv.middleCols(c, 100)).cwiseAbs().maxCoeff(), 1e-13);
  }
  EXPECT_LT((g_sum - g).cwiseAbs().maxCoeff(), 1e-11 * g.cwiseAbs().maxCoeff());
}

TEST(MlpTest, JsonRoundTripIsExactAndRejectsBadInput) {
  Rng rng(3);
  Mlp mlp(4, {8, 8}, 2);
  mlp.InitGlorot(rng);
  const Mlp back = Mlp::FromJsonString(mlp.ToJsonString(), "test");
  EXPECT_EQ(back.sizes(), mlp.sizes());
  EXPECT_TRUE(back.params() == mlp.params());
  EXPECT_THROW(Mlp::FromJsonString("{\"sizes\":[4,2],\"params\":[1]}", "t"), Error);
  EXPECT_THROW(Mlp::FromJsonString("{\"sizes\":[4,2],\"extra\":1}", "t"), Error);
  EXPECT_THROW(Mlp::FromJsonString("{", "t"), Error);
  // the precision round-trips; an unknown one is refused with the file's name
  Mlp f32 = mlp;
  f32.set_precision(Precision::kFloat32);
  EXPECT_EQ(Mlp::FromJsonString(f32.ToJsonString(), "test").precision(), Precision::kFloat32);
  EXPECT_EQ(Mlp::FromJsonString("{\"sizes\":[1,1],\"params\":[1,0]}", "t").precision(), Precision::kFloat64);
  try {
    Mlp::FromJsonString("{\"sizes\":[1,1],\"precision\":\"float16\",\"params\":[1,0]}", "net.json");
    FAIL() << "float16 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("net.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("float16"), std::string::npos) << e.what();
  }
}

// float32 arithmetic gives the float64 results to float accuracy, through the kernels ({32, 16}) and
// through Eigen ({5, 4}), for outputs, parameter and input gradients and JVPs; and the workspace
// refuses a Backward after a Forward of the other precision.
TEST(MlpTest, Float32AgreesWithFloat64ToFloatAccuracy) {
  for (const std::vector<int>& hidden : {std::vector<int>{32, 16}, std::vector<int>{5, 4}}) {
    Rng rng(11);
    Mlp f64(3, hidden, 2);
    f64.InitGlorot(rng, 1.0);
    Mlp f32 = f64;
    f32.set_precision(Precision::kFloat32);
    const Mat x = RandomMat(rng, 3, 300);
    const Mat w = RandomMat(rng, 2, 300);
    Vec v(f64.num_params());
    for (Index i = 0; i < v.size(); ++i) v[i] = rng.Normal();
    MlpWorkspace w64, w32;
    f64.Forward(x, &w64);
    f32.Forward(x, &w32);
    auto close = [](const auto& a, const auto& b) {
      return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, double(b.cwiseAbs().maxCoeff()));
    };
    EXPECT_LT(close(w32.output(), w64.output()), 1e-5);
    EXPECT_GT(close(w32.output(), w64.output()), 0.0);  // it did compute in float
    Vec g64(f64.num_params()), g32(f64.num_params());
    Mat gx64, gx32;
    f64.Backward(x, &w64, w, g64, &gx64);
    f32.Backward(x, &w32, w, g32, &gx32);
    EXPECT_LT((g32 - g64).norm() / g64.norm(), 1e-5);
    EXPECT_LT(close(gx32, gx64), 1e-5);
    Mat j64(2, 300), j32(2, 300);
    f64.Jvp(x, &w64, v, j64);
    f32.Jvp(x, &w32, v, j32);
    EXPECT_LT(close(j32, j64), 1e-5);
    EXPECT_DEATH(f64.Backward(x, &w32, w, g64), "precision");
  }
}

// The float32 passes use the network's float copy of its parameters, converted when they change: after
// every way of changing them the output is, bit for bit, that of a network built with those parameters.
TEST(MlpTest, Float32PassesFollowEveryChangeOfTheParameters) {
  Rng rng(5);
  const Mat x = RandomMat(rng, 3, 40);
  auto output = [&](const Mlp& net) {
    MlpWorkspace ws;
    net.Forward(x, &ws);
    return Mat(ws.output());
  };
  auto fresh = [&](const Vec& params) {
    Mlp net(3, {16, 16}, 2);
    net.set_precision(Precision::kFloat32);
    net.set_params(params);
    return output(net);
  };
  Mlp net(3, {16, 16}, 2);
  net.set_precision(Precision::kFloat32);
  net.InitGlorot(rng, 1.0);
  const Mat first = output(net);
  EXPECT_TRUE(first == fresh(net.params()));
  Vec moved = net.params();
  for (Index i = 0; i < moved.size(); ++i) moved[i] += 0.1 * rng.Normal();
  net.set_params(moved);
  EXPECT_TRUE(output(net) == fresh(moved));
  EXPECT_FALSE(output(net) == first);
  net.InitGlorot(rng, 1.0);
  EXPECT_TRUE(output(net) == fresh(net.params()));
  EXPECT_TRUE(output(Mlp::FromJsonString(net.ToJsonString(), "test")) == output(net));
  // parameters set in float64, then the precision changed
  Mlp later(3, {16, 16}, 2);
  later.set_params(moved);
  later.set_precision(Precision::kFloat32);
  EXPECT_TRUE(output(later) == fresh(moved));
}

// Input::kAsLastForward gives the bits of a Forward on that input, at other parameters too; in float32
// it reuses the converted input (a different x of the same shape is not read), in float64 it reads x;
// a batch of another size is refused.
TEST(MlpTest, AForwardOnTheLastInputReusesItsConvertedCopy) {
  for (const Precision precision : {Precision::kFloat32, Precision::kFloat64}) {
    Rng rng(9);
    Mlp net(3, {16, 16}, 1);
    net.set_precision(precision);
    net.InitGlorot(rng, 1.0);
    const Mat x = RandomMat(rng, 3, 30), other = RandomMat(rng, 3, 30);
    MlpWorkspace ws, check;
    net.Forward(x, &ws);
    Vec moved = net.params();
    for (Index i = 0; i < moved.size(); ++i) moved[i] += 0.1 * rng.Normal();
    net.set_params(moved);
    net.Forward(x, &ws, Input::kAsLastForward);
    net.Forward(x, &check);
    EXPECT_TRUE(ws.output() == check.output());
    net.Forward(other, &ws, Input::kAsLastForward);
    net.Forward(other, &check);
    EXPECT_EQ(ws.output() == check.output(), precision == Precision::kFloat64);
    EXPECT_DEATH(net.Forward(x.leftCols(20), &ws, Input::kAsLastForward), "cols");
  }
}

// An oracle file's network with huge layer sizes used to be allocated before its parameter count
// was checked (found while writing fuzz/oracle_file_fuzz.cc).
TEST(MlpTest, FromJsonStringChecksTheSizesBeforeAllocating) {
  EXPECT_EQ(MlpParamCount({4, 8, 2}, 1000), 8 * 5 + 2 * 9);
  EXPECT_EQ(MlpParamCount({4, 8, 2}, 57), -1);
  // (2^31 - 1) * 2^31 + 1 * 2^31 = 2^62 parameters, with no overflow on the way
  EXPECT_EQ(MlpParamCount({2147483647, 2147483647, 1}, int64_t(1) << 62), int64_t(1) << 62);
  EXPECT_EQ(MlpParamCount({2147483647, 2147483647, 1}, (int64_t(1) << 62) - 1), -1);
  try {
    Mlp::FromJsonString(R"({"sizes":[2147483647,2147483647,1],"params":[1]})", "oracle.json network");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("expected more than the given parameters"));
  }
}

// In a fresh process (the threadsafe death-test style re-runs the binary), so that no earlier network
// has fixed the blocking already: the first network's construction must fix it, whatever L1 the CPU
// reports, before any product of its training.
TEST(MlpTest, TheFirstNetworkFixesTheProductBlocking) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        Eigen::setCpuCacheSizes(48 * 1024, Eigen::l2CacheSize(), Eigen::l3CacheSize());
        const Mlp mlp(2, {4}, 1);
        std::exit(Eigen::l1CacheSize() == kProductBlockingL1 ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace thor::nn
