// Sums over the env copies of one batch that give the same rounding for every number of ranks: each
// rank computes a partial result per copy it steps, every rank gathers all of them and adds them up
// in copy order 0, 1, ..., N-1 (not a tree whose shape depends on the ranks). With one rank the
// gather is skipped; with one copy the sum is that copy's partial, bit for bit.
//
// The copies are split over the ranks in contiguous blocks (BlockBegin): rank r holds copies
// [first(), first() + count()).
#ifndef THOR_ALGOS_COPY_SUM_H_
#define THOR_ALGOS_COPY_SUM_H_

#include <vector>

#include "thor/core/comm.h"
#include "thor/core/types.h"

namespace thor::algos {

class CopySum {
 public:
  // `comm` must outlive this; throws thor::Error when there are fewer copies than ranks.
  CopySum(Comm* comm, int num_copies);

  Comm& comm() const { return *comm_; }
  int num_copies() const { return num_copies_; }
  int first() const { return first_; }  // the first copy this rank holds
  int count() const { return count_; }  // how many it holds
  int FirstOf(int rank) const;          // the first copy of `rank`

  // out (m) = the sum over all copies of the columns of `partials` (m x count(): column c is copy
  // first() + c's), added in copy order on every rank.
  void Sum(const Eigen::Ref<const Mat>& partials, Eigen::Ref<Vec> out);
  // The same for one value per copy.
  double Sum(const Eigen::Ref<const Vec>& partials);
  // every copy's column of `partials` (m x count()) on every rank: m x num_copies()
  const Mat& Gather(const Eigen::Ref<const Mat>& partials);
  // Seconds spent exchanging with the other ranks so far (0 on one rank).
  double comm_seconds() const { return comm_seconds_; }

 private:
  Comm* comm_;
  int num_copies_, first_, count_;
  std::vector<int> counts_;
  Mat mine_, all_;
  Vec one_;
  double comm_seconds_ = 0;
};

}  // namespace thor::algos

#endif  // THOR_ALGOS_COPY_SUM_H_
