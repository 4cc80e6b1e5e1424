#include "thor/algos/copy_sum.h"

#include <algorithm>
#include <chrono>

#include "thor/core/check.h"
#include "thor/core/error.h"

namespace thor::algos {

CopySum::CopySum(Comm* comm, int num_copies, int num_threads) : comm_(comm), num_copies_(num_copies) {
  THOR_CHECK(comm != nullptr);
  Require(num_copies >= comm->size(),
          Str("num_envs (", num_copies, ") is smaller than the number of ranks (", comm->size(),
              "): every rank steps at least one env copy; set num_envs >= ", comm->size()));
  first_ = FirstOf(comm->rank());
  count_ = FirstOf(comm->rank() + 1) - first_;
  pool_ = std::make_unique<ThreadPool>(std::min(num_threads, count_));
}

int CopySum::FirstOf(int rank) const { return BlockBegin(num_copies_, comm_->size(), rank); }

void CopySum::ForEach(const std::function<void(int c)>& task) {
  const auto t0 = std::chrono::steady_clock::now();
  pool_->Run(count_, task);
  for_each_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void CopySum::Fold(const Eigen::Ref<const Mat>& partials, const Combine& add, Eigen::Ref<Vec> out) {
  Reduce(partials, add, /*segment=*/0, out);
}

void CopySum::Sum(const Eigen::Ref<const Mat>& partials, Eigen::Ref<Vec> out) {
  // an element-wise add may go along the chain in segments, which pay off past two ranks
  Reduce(partials, [](Eigen::Ref<Vec> so_far, const Eigen::Ref<const Vec>& next) { so_far += next; },
         comm_->size() > 2 ? kSegmentDoubles : 0, out);
}

void CopySum::Reduce(const Eigen::Ref<const Mat>& partials, const Combine& add, int segment, Eigen::Ref<Vec> out) {
  THOR_CHECK_EQ(partials.cols(), count_);
  THOR_CHECK_EQ(out.size(), partials.rows());
  if (comm_->size() == 1) {
    // copy 0's own partial first: a sum of one copy keeps its -0.0
    out = partials.col(0);
    for (int c = 1; c < count_; ++c) add(out, partials.col(c));
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (partials.rows() * num_copies_ <= kGatherDoubles)
    Gathered(partials, add, out);
  else
    Chained(partials, add, segment, out);
  ++reductions_;
  comm_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void CopySum::Gathered(const Eigen::Ref<const Mat>& partials, const Combine& add, Eigen::Ref<Vec> out) {
  const int m = int(partials.rows()), size = comm_->size();
  gather_counts_.resize(size_t(size));
  for (int r = 0; r < size; ++r) gather_counts_[size_t(r)] = m * (FirstOf(r + 1) - FirstOf(r));
  mine_.resize(size_t(m) * size_t(count_));
  Eigen::Map<Mat>(mine_.data(), m, count_) = partials;
  all_.resize(size_t(m) * size_t(num_copies_));
  comm_->AllGather(mine_.data(), gather_counts_, all_.data());
  doubles_sent_ += int64_t(mine_.size());
  // every copy's partial, in copy order, on every rank: the chain's additions, one rank doing them all
  const Eigen::Map<const Mat> every(all_.data(), m, num_copies_);
  out = every.col(0);
  for (int c = 1; c < num_copies_; ++c) add(out, every.col(c));
}

void CopySum::Chained(const Eigen::Ref<const Mat>& partials, const Combine& add, int segment, Eigen::Ref<Vec> out) {
  const int rank = comm_->rank(), size = comm_->size();
  const int m = int(partials.rows());
  const int piece = segment > 0 ? segment : m;
  // each segment: the result over the copies before this rank's, then this rank's copies in order
  // (from copy 0's own partial on rank 0). Segments suit an element-wise add only: each element then
  // goes through the additions it would in one chain of the whole vector.
  for (int at = 0; at < m; at += piece) {
    const int n = std::min(piece, m - at);
    auto so_far = out.segment(at, n);
    int c = 0;
    if (rank == 0) {
      so_far = partials.col(0).segment(at, n);
      c = 1;
    } else {
      comm_->ReceiveDoubles(rank - 1, so_far.data(), n);
    }
    for (; c < count_; ++c) add(so_far, partials.col(c).segment(at, n));
    if (rank + 1 < size) {
      comm_->SendDoubles(rank + 1, so_far.data(), n);
      doubles_sent_ += n;
    }
  }
  comm_->Broadcast(out.data(), m, /*root=*/size - 1);
  if (rank == size - 1) doubles_sent_ += m;
}

double CopySum::Sum(const Eigen::Ref<const Vec>& partials) {
  one_.resize(1);
  Sum(partials.transpose(), one_);
  return one_[0];
}

}  // namespace thor::algos
