#include "thor/algos/copy_sum.h"

#include <chrono>

#include "thor/core/check.h"
#include "thor/core/error.h"

namespace thor::algos {

CopySum::CopySum(Comm* comm, int num_copies) : comm_(comm), num_copies_(num_copies) {
  THOR_CHECK(comm != nullptr);
  Require(num_copies >= comm->size(),
          Str("num_envs (", num_copies, ") is smaller than the number of ranks (", comm->size(),
              "): every rank steps at least one env copy; set num_envs >= ", comm->size()));
  first_ = FirstOf(comm->rank());
  count_ = FirstOf(comm->rank() + 1) - first_;
}

int CopySum::FirstOf(int rank) const { return BlockBegin(num_copies_, comm_->size(), rank); }

const Mat& CopySum::Gather(const Eigen::Ref<const Mat>& partials) {
  THOR_CHECK_EQ(partials.cols(), count_);
  const Index m = partials.rows();
  all_.resize(m, num_copies_);
  if (comm_->size() == 1) {
    all_ = partials;
    return all_;
  }
  mine_ = partials;  // contiguous
  counts_.resize(size_t(comm_->size()));
  for (int r = 0; r < comm_->size(); ++r) counts_[size_t(r)] = int(m) * (FirstOf(r + 1) - FirstOf(r));
  const auto t0 = std::chrono::steady_clock::now();
  comm_->AllGather(mine_.data(), counts_, all_.data());
  comm_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return all_;
}

void CopySum::Sum(const Eigen::Ref<const Mat>& partials, Eigen::Ref<Vec> out) {
  const Mat& all = Gather(partials);
  THOR_CHECK_EQ(out.size(), all.rows());
  // copy order, starting from copy 0's partial (not from +0: a sum of one copy keeps its -0.0)
  out = all.col(0);
  for (int c = 1; c < num_copies_; ++c) out += all.col(c);
}

double CopySum::Sum(const Eigen::Ref<const Vec>& partials) {
  one_.resize(1);
  Sum(partials.transpose(), one_);
  return one_[0];
}

}  // namespace thor::algos
