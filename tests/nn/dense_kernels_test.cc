#include "nn/dense_kernels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "thor/core/rng.h"

namespace thor::nn::kernels {
namespace {

Mat RandomMat(Rng& rng, Index r, Index c) {
  Mat m(r, c);
  for (Index i = 0; i < m.size(); ++i) m.data()[i] = rng.Normal();
  return m;
}

// The kernels' tanh on x, and its worst relative error against libm's tanh in double (absolute where
// tanh is 0).
template <typename T>
double WorstTanhError(const std::vector<T>& x, std::vector<T>* y) {
  *y = x;
  Tanh(y->data(), Index(y->size()));
  double worst = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double want = std::tanh(double(x[i])), got = double((*y)[i]);
    worst = std::max(worst, want == 0 ? std::abs(got) : std::abs(got - want) / std::abs(want));
  }
  return worst;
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
  ASSERT_NE(x.size() % 4, 0u);  // a part of a vector at the end, with 4 doubles a vector or 8
  std::vector<double> y;
  // measured 4.8e-16; an error in a series coefficient or the reduction gives 1e-12 or worse
  EXPECT_LT(WorstTanhError(x, &y), 1e-15);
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

TEST(DenseKernelsTest, FloatTanhAgreesWithLibmToAFewFloatUlps) {
  std::vector<float> x;
  for (float v = -12.0f; v <= 12.0f; v += 1.0f / 512) x.push_back(v);
  for (float v = 1e-30f; v < 1.0f; v *= 1.7f) {
    x.push_back(v);
    x.push_back(-v);
  }
  x.push_back(0.0f);
  x.push_back(-0.0f);
  std::vector<float> y;
  EXPECT_LT(WorstTanhError(x, &y), 4 * 6e-8);  // float's epsilon is 1.2e-7: within 2 ulps
  for (size_t i = 0; i < x.size(); ++i) EXPECT_EQ(std::signbit(y[i]), std::signbit(x[i])) << x[i];
}

// The float tanh at the special values, odd to the last bit (its sign goes onto the numerator with an
// xor, so a lost sign of zero or a wrong sign beyond the clamp would show here).
TEST(DenseKernelsTest, FloatTanhSpecialValuesAndSymmetry) {
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> x = {0.0f, -0.0f, inf, -inf, 20.0f, -20.0f, 9.5f, -1e-40f, std::nanf(""), 0.3f, -0.3f};
  for (float v = 1.0f / 1024; v < 12.0f; v *= 1.37f) {
    x.push_back(v);
    x.push_back(-v);
  }
  std::vector<float> y = x;
  Tanh(y.data(), Index(y.size()));
  EXPECT_EQ(y[0], 0.0f);
  EXPECT_FALSE(std::signbit(y[0]));
  EXPECT_TRUE(std::signbit(y[1]));
  EXPECT_EQ(y[2], 1.0f);
  EXPECT_EQ(y[3], -1.0f);
  EXPECT_EQ(y[4], 1.0f);
  EXPECT_EQ(y[5], -1.0f);
  EXPECT_EQ(y[6], 1.0f);  // tanh(9.5) rounds to 1 in float
  EXPECT_NEAR(y[7], -1e-40f, 1e-44f);
  EXPECT_TRUE(std::isnan(y[8]));
  for (size_t i = 9; i + 1 < x.size(); i += 2) EXPECT_EQ(y[i], -y[i + 1]) << x[i];
}

struct Shape {
  Index m, k, n;
};

// The kernels take tanh on groups of vectors (in Tanh and in kBiasTanh's tiles), on single vectors
// and on the part of one at an array's end: every value must come out the same bits whichever of them
// it went through, since the grouping is a matter of speed only. Checked against a one-value Tanh,
// which goes through the part of a vector, for arrays of several lengths (whole groups followed by
// single vectors, by a part of one, or by both).
template <typename T>
void ExpectTanhIndependentOfGrouping() {
  Rng rng(11);
  std::vector<T> x(1000);
  for (T& v : x) v = T(4 * rng.Normal());
  std::vector<T> alone = x;
  for (T& v : alone) Tanh(&v, 1);
  for (size_t count : {size_t(1000), size_t(999), size_t(203), size_t(17)}) {
    std::vector<T> y(x.begin(), x.begin() + count);
    Tanh(y.data(), Index(count));
    for (size_t i = 0; i < count; ++i) ASSERT_EQ(y[i], alone[i]) << "count " << count << ", value " << i;
  }
}
TEST(DenseKernelsTest, TanhGivesTheSameBitsWhicheverGroupAValueIsIn) {
  ExpectTanhIndependentOfGrouping<double>();
  ExpectTanhIndependentOfGrouping<float>();
}

// The kernels in double and in float against Eigen in the same type, over row counts from one to
// several register tiles (4 vectors each) with every remainder, inner dimensions below and above a
// tile's 6 columns, batch widths with and without a remainder, and strided operands.
template <typename T>
class GemmTest : public ::testing::Test {
 protected:
  using MatT = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  static std::vector<Shape> Shapes() {
    constexpr Index L = Lanes<T>();
    return {{L, 1, 1}, {L, 5, 7}, {2 * L, 2, 4}, {3 * L, 32, 9}, {4 * L, 32, 257}, {5 * L, 3, 6}, {8 * L, 64, 33},
            {9 * L, 7, 5}};
  }
  static MatT Random(Rng& rng, Index r, Index c) { return RandomMat(rng, r, c).cast<T>(); }
  static double Tolerance() { return std::is_same_v<T, double> ? 1e-13 : 2e-5; }
};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(GemmTest, Scalars);

TYPED_TEST(GemmTest, EveryEpilogueMatchesEigenWithStridedOperands) {
  using T = TypeParam;
  using M = typename TestFixture::MatT;
  for (const auto& [m, k, n] : TestFixture::Shapes()) {
    SCOPED_TRACE(::testing::Message() << "m " << m << " k " << k << " n " << n);
    Rng rng(uint64_t(m * 1000 + k * 10 + n));
    const M A = TestFixture::Random(rng, m, k);
    const M b = TestFixture::Random(rng, m, 1);
    // operands are blocks of taller matrices, so leading dimensions differ from the row counts
    const M Xbig = TestFixture::Random(rng, k + 3, n);
    const M X = Xbig.topRows(k);
    const M Tact = TestFixture::Random(rng, m, n).array().tanh().matrix();  // activations for kTanhGrad
    const M AX = A * X;
    for (Epilogue e :
         {Epilogue::kStore, Epilogue::kAdd, Epilogue::kBias, Epilogue::kBiasTanh, Epilogue::kTanhGrad}) {
      const M Y0 = TestFixture::Random(rng, m + 5, n);
      M Y = Y0;
      M Tbig = M::Zero(m + 5, n);
      Tbig.topRows(m) = Tact;
      Gemm<T>(e, A.data(), m, k, Xbig.data(), Xbig.rows(), n, Y.data(), Y.rows(), b.data(), Tbig.data());
      M want;
      switch (e) {
        case Epilogue::kStore: want = AX; break;
        case Epilogue::kAdd: want = Y0.topRows(m) + AX; break;
        case Epilogue::kBias: want = AX.colwise() + b.col(0); break;
        case Epilogue::kBiasTanh: want = (AX.colwise() + b.col(0)).array().tanh().matrix(); break;
        case Epilogue::kTanhGrad: want = (AX.array() * (T(1) - Tact.array().square())).matrix(); break;
      }
      const double err = double((Y.topRows(m) - want).cwiseAbs().maxCoeff()) /
                         std::max(1.0, double(want.cwiseAbs().maxCoeff()));
      EXPECT_LT(err, TestFixture::Tolerance()) << "epilogue " << int(e);
      EXPECT_EQ(Y.bottomRows(5), Y0.bottomRows(5)) << "epilogue " << int(e);  // rows below m are left alone
      if (e == Epilogue::kBiasTanh) {
        // the tile's tanh is the same function as Tanh's, to the last bit
        M Z = Y0;
        Gemm<T>(Epilogue::kBias, A.data(), m, k, Xbig.data(), Xbig.rows(), n, Z.data(), Z.rows(), b.data());
        M tanh_of_z = Z.topRows(m);
        Tanh(tanh_of_z.data(), tanh_of_z.size());
        EXPECT_EQ(Y.topRows(m), tanh_of_z);
      }
    }
  }
}

TYPED_TEST(GemmTest, AddOuterProductsMatchesEigen) {
  using T = TypeParam;
  using M = typename TestFixture::MatT;
  for (const auto& [m, k, n] : TestFixture::Shapes()) {
    SCOPED_TRACE(::testing::Message() << "m " << m << " k " << k << " n " << n);
    Rng rng(uint64_t(7 + m * 1000 + k * 10 + n));
    const M Ybig = TestFixture::Random(rng, m + 2, n);
    const M Xbig = TestFixture::Random(rng, k + 1, n);
    const M G0 = TestFixture::Random(rng, m, k);
    M G = G0;
    AddOuterProducts<T>(Ybig.data(), m, Ybig.rows(), Xbig.data(), k, Xbig.rows(), n, G.data());
    const M want = G0 + Ybig.topRows(m) * Xbig.topRows(k).transpose();
    const double err =
        double((G - want).cwiseAbs().maxCoeff()) / std::max(1.0, double(want.cwiseAbs().maxCoeff()));
    EXPECT_LT(err, TestFixture::Tolerance());
  }
}

TEST(DenseKernelsDeathTest, RowCountsTheKernelsDoNotTakeAreRefused) {
  EXPECT_TRUE(RowsSupported<double>(8));
  EXPECT_TRUE(RowsSupported<double>(64));
  EXPECT_FALSE(RowsSupported<double>(0));
  EXPECT_FALSE(RowsSupported<double>(7));
  EXPECT_FALSE(RowsSupported<double>(12));
  EXPECT_TRUE(RowsSupported<float>(32));
  EXPECT_FALSE(RowsSupported<float>(8));
  const Mat A = Mat::Ones(12, 2), X = Mat::Ones(2, 3);
  Mat Y(12, 3);
  // a caller's bug, so a check that aborts with the condition
  EXPECT_DEATH(Gemm<double>(Epilogue::kStore, A.data(), 12, 2, X.data(), 2, 3, Y.data(), 12), "RowsSupported");
  EXPECT_DEATH(Gemm<double>(Epilogue::kBias, A.data(), 8, 2, X.data(), 2, 3, Y.data(), 8), "bias");  // no bias
}

}  // namespace
}  // namespace thor::nn::kernels
