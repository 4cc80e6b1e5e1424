#include "thor/algos/copy_sum.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "testing/thread_ranks.h"
#include "thor/core/error.h"

namespace thor::algos {
namespace {

// Partials whose sum depends on the order of the additions: in copy order
// ((1e16 + 1) - 1e16) + 1 + 0.5 = 1.5, while a sum per rank first gives 0.5 or 1 for two ranks.
Mat Partials() {
  Mat p(2, 5);
  p << 1e16, 1, -1e16, 1, 0.5,  //
      -0.0, -0.0, -0.0, -0.0, -0.0;
  return p;
}

TEST(CopySumTest, SumsInCopyOrderOnEveryRankForEveryNumberOfRanksAndThreads) {
  const Mat world = Partials();
  for (int size = 1; size <= 5; ++size) {
    for (int threads : {1, 2}) {
      SCOPED_TRACE(::testing::Message() << size << " ranks, " << threads << " threads");
      testing::RunOnThreadRanks(size, [&](Comm& comm) {
        CopySum sum(&comm, 5, threads);
        EXPECT_EQ(sum.first(), BlockBegin(5, size, comm.rank()));
        EXPECT_EQ(sum.count(), BlockBegin(5, size, comm.rank() + 1) - sum.first());
        // the partials as a rank forms them: over its threads, each copy into its own column
        Mat mine(2, sum.count());
        sum.ForEach([&](int c) { mine.col(c) = world.col(sum.first() + c); });
        Vec out(2);
        sum.Sum(mine, out);
        EXPECT_EQ(out[0], 1.5);
        EXPECT_TRUE(std::signbit(out[1])) << "a sum of -0.0 stays -0.0";
        // one value per copy
        EXPECT_EQ(sum.Sum(Vec(mine.row(0).transpose())), 1.5);
        // small sums are gathered: each rank sends its copies' partials once (2 + 1 doubles a copy)
        EXPECT_EQ(sum.reductions(), size > 1 ? 2 : 0);
        EXPECT_EQ(sum.doubles_sent(), size > 1 ? 3 * sum.count() : 0);
      });
    }
  }
}

// Partials of many rows, each row's sum depending on the order of its additions (row i: copy i mod 5
// holds 1e16, the next -1e16, the others 1 or 0.5), so that a sum that is not in copy order, or a
// segment that skips a rank's copies, gives another value in some row.
Mat LargePartials(int rows, int copies) {
  Mat p(rows, copies);
  for (int i = 0; i < rows; ++i)
    for (int c = 0; c < copies; ++c) {
      const int j = (c - i % copies + copies) % copies;
      p(i, c) = j == 0 ? 1e16 : j == 1 ? -1e16 : (c % 2 ? 1.0 : 0.5);
    }
  return p;
}

Vec InCopyOrder(const Mat& p) {
  Vec out = p.col(0);
  for (Index c = 1; c < p.cols(); ++c) out += p.col(c);
  return out;
}

// Larger sums go along the chain, in segments on more than two ranks; Fold's whole vectors at a time.
TEST(CopySumTest, LargeSumsGoAlongTheChainInSegmentsWithTheSameBits) {
  const int copies = 5;
  for (int rows : {CopySum::kGatherDoubles / copies + 1, 2 * CopySum::kSegmentDoubles + 7}) {
    const Mat world = LargePartials(rows, copies);
    const Vec expected = InCopyOrder(world);
    Vec reversed = world.col(copies - 1);
    for (int c = copies - 2; c >= 0; --c) reversed += world.col(c);
    ASSERT_NE(expected, reversed) << "the partials tell the orders apart";
    for (int size = 1; size <= 5; ++size) {
      SCOPED_TRACE(::testing::Message() << rows << " rows, " << size << " ranks");
      testing::RunOnThreadRanks(size, [&](Comm& comm) {
        CopySum sum(&comm, copies);
        Vec out(rows);
        sum.Sum(world.middleCols(sum.first(), sum.count()), out);
        EXPECT_EQ(out, expected);
        Vec folded(rows);
        sum.Fold(
            world.middleCols(sum.first(), sum.count()),
            [](Eigen::Ref<Vec> so_far, const Eigen::Ref<const Vec>& next) { so_far += next; }, folded);
        EXPECT_EQ(folded, expected);
        // m doubles to the next rank per chain, and m more from the last rank, the broadcast's root
        const int per_chain = comm.rank() + 1 < size ? rows : 0;
        const int root = comm.rank() == size - 1 ? rows : 0;
        EXPECT_EQ(sum.doubles_sent(), size > 1 ? 2 * (per_chain + root) : 0);
      });
    }
  }
}

TEST(CopySumTest, FoldCombinesInCopyOrder) {
  // a combination that is not associative: x <- 2 x + next, from copy 0's value: 2 (2 (2 1 + 2) + 3) + 4
  Mat world(1, 4);
  world << 1, 2, 3, 4;
  for (int size = 1; size <= 4; ++size)
    testing::RunOnThreadRanks(size, [&](Comm& comm) {
      CopySum sum(&comm, 4);
      Vec out(1);
      sum.Fold(
          world.middleCols(sum.first(), sum.count()),
          [](Eigen::Ref<Vec> so_far, const Eigen::Ref<const Vec>& next) { so_far = 2 * so_far + next; }, out);
      EXPECT_EQ(out[0], 2 * (2 * (2 * 1 + 2) + 3) + 4) << size << " ranks";
    });
}

TEST(CopySumTest, ForEachRunsEveryCopyOnceOverTheThreads) {
  CopySum sum(&SerialComm(), 7, /*num_threads=*/3);
  EXPECT_EQ(sum.num_threads(), 3);
  std::vector<std::atomic<int>> runs(7);
  sum.ForEach([&](int c) { ++runs[size_t(c)]; });
  for (int c = 0; c < 7; ++c) EXPECT_EQ(runs[size_t(c)], 1) << "copy " << c;
  // never more threads than copies
  EXPECT_EQ(CopySum(&SerialComm(), 2, /*num_threads=*/8).num_threads(), 2);
}

TEST(CopySumTest, OneCopyIsItsOwnPartialAndFewerCopiesThanRanksIsRefused) {
  const Mat world = Partials().leftCols(1);
  CopySum one(&SerialComm(), 1);
  Vec out(2);
  one.Sum(world, out);
  EXPECT_EQ(out, world.col(0));
  testing::RunOnThreadRanks(3, [&](Comm& comm) {
    try {
      CopySum sum(&comm, 2);
      FAIL() << "2 copies on 3 ranks were accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("num_envs (2) is smaller than the number of ranks (3)"), std::string::npos);
    }
  });
}

}  // namespace
}  // namespace thor::algos
