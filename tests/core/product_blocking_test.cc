#include "thor/core/product_blocking.h"

#include <gtest/gtest.h>

#include "thor/core/rng.h"
#include "thor/core/types.h"

namespace thor {
namespace {

Mat NormalMat(Rng& rng, Index rows, Index cols) {
  Mat m(rows, cols);
  for (Index j = 0; j < cols; ++j)
    for (Index i = 0; i < rows; ++i) m(i, j) = rng.Normal();
  return m;
}

// A weight gradient's shape: the inner dimension is the batch, far longer than one block.
Mat BatchProduct() {
  Rng rng(7);
  const Mat a = NormalMat(rng, 16, 20000);
  const Mat b = NormalMat(rng, 20000, 16);
  return a * b;
}

void PretendL1(std::ptrdiff_t bytes) { Eigen::setCpuCacheSizes(bytes, Eigen::l2CacheSize(), Eigen::l3CacheSize()); }

TEST(ProductBlockingTest, AProductsBitsDependOnTheL1ItIsBlockedFor) {
  PretendL1(48 * 1024);
  const Mat on_48k = BatchProduct();
  PretendL1(32 * 1024);
  const Mat on_32k = BatchProduct();
  EXPECT_GT((on_48k - on_32k).cwiseAbs().maxCoeff(), 0.0);  // the reason for FixProductBlocking
  EXPECT_LT((on_48k - on_32k).cwiseAbs().maxCoeff(), 1e-9 * on_32k.cwiseAbs().maxCoeff());
}

TEST(ProductBlockingTest, FixedBlockingGivesTheSameBitsWhateverTheCpuSays) {
  PretendL1(kProductBlockingL1);
  const Mat reference = BatchProduct();
  for (std::ptrdiff_t l1 : {16 * 1024, 48 * 1024, 64 * 1024}) {
    PretendL1(l1);
    FixProductBlocking();
    EXPECT_EQ(Eigen::l1CacheSize(), kProductBlockingL1);
    const Mat product = BatchProduct();
    EXPECT_EQ((product - reference).cwiseAbs().maxCoeff(), 0.0) << "on a CPU reporting an L1 of " << l1;
  }
}

}  // namespace
}  // namespace thor
