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
  THOR_CHECK_EQ(partials.cols(), count_);
  THOR_CHECK_EQ(out.size(), partials.rows());
  const int rank = comm_->rank(), size = comm_->size();
  const int m = int(partials.rows());
  const auto t0 = std::chrono::steady_clock::now();
  // the result over the copies before this rank's, then this rank's copies in order (starting from
  // copy 0's own partial on rank 0: a sum of one copy keeps its -0.0)
  int c = 0;
  if (rank == 0) {
    out = partials.col(0);
    c = 1;
  } else {
    comm_->ReceiveDoubles(rank - 1, out.data(), m);
  }
  const auto t1 = std::chrono::steady_clock::now();
  for (; c < count_; ++c) add(out, partials.col(c));
  if (size == 1) return;
  const auto t2 = std::chrono::steady_clock::now();
  if (rank + 1 < size) {
    comm_->SendDoubles(rank + 1, out.data(), m);
    doubles_sent_ += m;
  }
  comm_->Broadcast(out.data(), m, /*root=*/size - 1);
  if (rank == size - 1) doubles_sent_ += m;
  ++reductions_;
  comm_seconds_ += std::chrono::duration<double>(t1 - t0).count() +
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count();
}

void CopySum::Sum(const Eigen::Ref<const Mat>& partials, Eigen::Ref<Vec> out) {
  Fold(partials, [](Eigen::Ref<Vec> so_far, const Eigen::Ref<const Vec>& next) { so_far += next; }, out);
}

double CopySum::Sum(const Eigen::Ref<const Vec>& partials) {
  one_.resize(1);
  Sum(partials.transpose(), one_);
  return one_[0];
}

}  // namespace thor::algos
