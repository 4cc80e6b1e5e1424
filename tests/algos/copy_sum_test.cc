#include "thor/algos/copy_sum.h"

#include <gtest/gtest.h>

#include <cstring>

#include "thor/core/error.h"

namespace thor::algos {
namespace {

// Rank `rank` of `size` ranks in one process: the other ranks' parts of a gather come from `world`
// (every copy's partials, m x copies), as the real ranks would send them.
class FakeRank final : public Comm {
 public:
  FakeRank(int rank, int size, const Mat& world) : rank_(rank), size_(size), world_(world) {}
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void AllGather(const double* mine, const std::vector<int>& counts, double* all) override {
    int at = 0;
    for (int r = 0; r < size_; ++r) {
      const double* from = r == rank_ ? mine : world_.data() + at;
      std::memcpy(all + at, from, sizeof(double) * size_t(counts[size_t(r)]));
      at += counts[size_t(r)];
    }
  }
  void Broadcast(std::string*) override {}
  void Barrier() override {}
  void Send(int, const std::vector<int64_t>&) override {}
  bool Receive(std::vector<int64_t>*, int*, bool) override { return false; }
  [[noreturn]] void Abort(int) override { std::abort(); }

 private:
  int rank_, size_;
  const Mat& world_;
};

// Partials whose sum depends on the order of the additions: in copy order
// ((1e16 + 1) - 1e16) + 1 + 0.5 = 1.5, while a sum per rank first gives 0.5 or 1 for two ranks.
Mat Partials() {
  Mat p(2, 5);
  p << 1e16, 1, -1e16, 1, 0.5,  //
      -0.0, -0.0, -0.0, -0.0, -0.0;
  return p;
}

TEST(CopySumTest, SumsInCopyOrderOnEveryRankForEveryNumberOfRanks) {
  const Mat world = Partials();
  for (int size = 1; size <= 5; ++size) {
    for (int rank = 0; rank < size; ++rank) {
      SCOPED_TRACE(::testing::Message() << "rank " << rank << " of " << size);
      FakeRank comm(rank, size, world);
      CopySum sum(&comm, 5);
      EXPECT_EQ(sum.first(), BlockBegin(5, size, rank));
      EXPECT_EQ(sum.count(), BlockBegin(5, size, rank + 1) - sum.first());
      Vec out(2);
      sum.Sum(world.middleCols(sum.first(), sum.count()), out);
      EXPECT_EQ(out[0], 1.5);
      EXPECT_TRUE(std::signbit(out[1])) << "a sum of -0.0 stays -0.0";
      EXPECT_EQ(sum.Gather(world.middleCols(sum.first(), sum.count())), world);
      // one value per copy
      const Mat row = world.topRows(1);
      FakeRank scalar_comm(rank, size, row);
      CopySum scalar(&scalar_comm, 5);
      EXPECT_EQ(scalar.Sum(Vec(row.row(0).segment(sum.first(), sum.count()).transpose())), 1.5);
    }
  }
}

TEST(CopySumTest, OneCopyIsItsOwnPartialAndFewerCopiesThanRanksIsRefused) {
  const Mat world = Partials().leftCols(1);
  CopySum one(&SerialComm(), 1);
  Vec out(2);
  one.Sum(world, out);
  EXPECT_EQ(out, world.col(0));
  FakeRank third(0, 3, world);
  try {
    CopySum sum(&third, 2);
    FAIL() << "2 copies on 3 ranks were accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("num_envs (2) is smaller than the number of ranks (3)"), std::string::npos);
  }
}

}  // namespace
}  // namespace thor::algos
