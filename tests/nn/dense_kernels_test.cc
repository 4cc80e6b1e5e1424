#include "nn/dense_kernels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "thor/core/rng.h"

namespace thor::nn::kernels {
namespace {

Mat RandomMat(Rng& rng, Index r, Index c) {
  Mat m(r, c);
  for (Index i = 0; i < m.size(); ++i) m.data()[i] = rng.Normal();
  return m;
}

double MaxRelativeError(const Mat& got, const Mat& want) {
  return (got - want).cwiseAbs().maxCoeff() / std::max(1.0, want.cwiseAbs().maxCoeff());
}

TEST(DenseKernelsTest, TanhAgreesWithLibmToAFewUlps) {
  std::vector<double> x;
  for (double v = -25.0; v <= 25.0; v += 1.0 / 1024) x.push_back(v);
  for (double v = 1e-300; v < 1.0; v *= 1.7) {
    x.push_back(v);
    x.push_back(-v);
  }
  x.push_back(0.125);  // around the ends of the reduction ranges
  x.push_back(std::log(2.0) / 4);
  x.push_back(19.0);
  x.push_back(20.5);
  std::vector<double> y = x;
  Tanh(y.data(), Index(y.size()));  // also covers the unrolled loop and the tail (size % 32 != 0)
  ASSERT_NE(y.size() % 32, 0u);
  double worst = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double want = std::tanh(x[i]);
    worst = std::max(worst, want == 0 ? std::abs(y[i]) : std::abs(y[i] - want) / std::abs(want));
  }
  // measured 4.8e-16; an error in a series coefficient or the reduction gives 1e-12 or worse
  EXPECT_LT(worst, 1e-15);
}

TEST(DenseKernelsTest, TanhSpecialValuesAndSymmetry) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> x = {0.0, -0.0, inf, -inf, 40.0, -1e-310, std::nan(""), 0.3, -0.3};
  Tanh(x.data(), Index(x.size()));
  EXPECT_EQ(x[0], 0.0);
  EXPECT_FALSE(std::signbit(x[0]));
  EXPECT_TRUE(std::signbit(x[1]));
  EXPECT_EQ(x[2], 1.0);
  EXPECT_EQ(x[3], -1.0);
  EXPECT_EQ(x[4], 1.0);
  EXPECT_NEAR(x[5], -1e-310, 1e-320);
  EXPECT_TRUE(std::isnan(x[6]));
  EXPECT_EQ(x[7], -x[8]);  // odd to the last bit
}

struct Shape {
  Index m, k, n;
};

class GemmTest : public ::testing::TestWithParam<Shape> {};

TEST_P(GemmTest, EveryEpilogueMatchesEigenWithStridedOperands) {
  const auto [m, k, n] = GetParam();
  Rng rng(uint64_t(m * 1000 + k * 10 + n));
  const Mat A = RandomMat(rng, m, k);
  const Vec b = RandomMat(rng, m, 1);
  // operands are blocks of taller matrices, so leading dimensions differ from the row counts
  Mat Xbig = RandomMat(rng, k + 3, n);
  const Mat X = Xbig.topRows(k);
  const Mat T = RandomMat(rng, m, n).array().tanh().matrix();  // activations for kTanhGrad
  const Mat AX = A * X;
  for (Epilogue e : {Epilogue::kStore, Epilogue::kAdd, Epilogue::kBias, Epilogue::kBiasTanh, Epilogue::kTanhGrad}) {
    const Mat Y0 = RandomMat(rng, m + 5, n);
    Mat Y = Y0;
    Mat Tbig = Mat::Zero(m + 5, n);
    Tbig.topRows(m) = T;
    Gemm(e, A.data(), m, k, Xbig.data(), Xbig.rows(), n, Y.data(), Y.rows(), b.data(), Tbig.data());
    Mat want;
    switch (e) {
      case Epilogue::kStore: want = AX; break;
      case Epilogue::kAdd: want = Y0.topRows(m) + AX; break;
      case Epilogue::kBias: want = AX.colwise() + b; break;
      case Epilogue::kBiasTanh: want = (AX.colwise() + b).array().tanh().matrix(); break;
      case Epilogue::kTanhGrad: want = (AX.array() * (1.0 - T.array().square())).matrix(); break;
    }
    EXPECT_LT(MaxRelativeError(Y.topRows(m), want), 1e-13) << "epilogue " << int(e);
    // rows below m are left alone
    EXPECT_EQ(Y.bottomRows(5), Y0.bottomRows(5)) << "epilogue " << int(e);
  }
}

TEST_P(GemmTest, AddOuterProductsMatchesEigen) {
  const auto [m, k, n] = GetParam();
  Rng rng(uint64_t(7 + m * 1000 + k * 10 + n));
  const Mat Ybig = RandomMat(rng, m + 2, n);
  const Mat Xbig = RandomMat(rng, k + 1, n);
  const Mat G0 = RandomMat(rng, m, k);
  Mat G = G0;
  AddOuterProducts(Ybig.data(), m, Ybig.rows(), Xbig.data(), k, Xbig.rows(), n, G.data());
  const Mat want = G0 + Ybig.topRows(m) * Xbig.topRows(k).transpose();
  EXPECT_LT(MaxRelativeError(G, want), 1e-13);
}

// Row counts from one to several register tiles (32 rows each) with every remainder; inner
// dimensions below and above a tile's 4 columns; batch widths with and without a remainder.
INSTANTIATE_TEST_SUITE_P(Shapes, GemmTest,
                         ::testing::Values(Shape{8, 1, 1}, Shape{8, 5, 7}, Shape{16, 2, 4}, Shape{24, 32, 9},
                                           Shape{32, 32, 257}, Shape{40, 3, 6}, Shape{64, 64, 33},
                                           Shape{72, 7, 5}, Shape{96, 33, 12}));

TEST(DenseKernelsDeathTest, RowCountsTheKernelsDoNotTakeAreRefused) {
  EXPECT_TRUE(RowsSupported(8));
  EXPECT_TRUE(RowsSupported(64));
  EXPECT_FALSE(RowsSupported(0));
  EXPECT_FALSE(RowsSupported(7));
  EXPECT_FALSE(RowsSupported(12));
  const Mat A = Mat::Ones(12, 2), X = Mat::Ones(2, 3);
  Mat Y(12, 3);
  // a caller's bug, so a check that aborts with the condition
  EXPECT_DEATH(Gemm(Epilogue::kStore, A.data(), 12, 2, X.data(), 2, 3, Y.data(), 12), "RowsSupported");
  EXPECT_DEATH(Gemm(Epilogue::kBias, A.data(), 8, 2, X.data(), 2, 3, Y.data(), 8), "bias");  // no bias given
}

}  // namespace
}  // namespace thor::nn::kernels
