// The env copies of one batch, as the ranks and threads of a run hold them, and the sums over them.
//
// The copies are split over the ranks in contiguous blocks (BlockBegin): rank r holds copies
// [first(), first() + count()). Within a rank, ForEach runs a task per copy on the run's threads;
// each task writes that copy's results only, so nothing depends on the number of threads.
//
// A sum over the copies gives the same bits for every number of ranks and threads: each copy's
// partial result is added in copy order 0, 1, ..., N-1, left to right, as one process adding them
// all would. Over ranks there are two ways to do that, with the same arithmetic:
// - Small results (m x num_copies <= kGatherDoubles): every rank gathers every copy's partial
//   (MPI's all-gather, about log2(ranks) hops) and adds them all in copy order itself.
// - Larger ones: the running sum is passed along the chain of ranks: rank r receives the sum of
//   copies [0, first()) from rank r-1, adds its own copies in order and passes it on; the last rank
//   broadcasts the total. A sum sends m doubles per rank, whatever the number of copies and the
//   batch. On more than two ranks Sum passes it in segments of kSegmentDoubles, so that rank r+1
//   adds a segment while rank r adds the next one: the chain's N - 1 hops carry a segment each, not
//   the whole vector.
// With one copy the sum is that copy's partial, bit for bit. Fold does the same for other ways of
// combining per-copy results (the observation filter's statistics, minima and maxima), whole
// vectors at a time.
#ifndef THOR_ALGOS_COPY_SUM_H_
#define THOR_ALGOS_COPY_SUM_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "thor/core/comm.h"
#include "thor/core/thread_pool.h"
#include "thor/core/types.h"

namespace thor::algos {

class CopySum {
 public:
  // A result of at most this many doubles over all copies is gathered rather than chained.
  static constexpr int kGatherDoubles = 4096;
  // The chain's segment of a Sum on more than two ranks.
  static constexpr int kSegmentDoubles = 1024;

  // `comm` must outlive this; ForEach runs on num_threads threads (at most one per copy of this rank,
  // the caller's among them). Throws thor::Error when there are fewer copies than ranks.
  CopySum(Comm* comm, int num_copies, int num_threads = 1);

  Comm& comm() const { return *comm_; }
  int num_copies() const { return num_copies_; }
  int first() const { return first_; }  // the first copy this rank holds
  int count() const { return count_; }  // how many it holds
  int FirstOf(int rank) const;          // the first copy of `rank`
  int num_threads() const { return pool_->num_threads(); }

  // Runs task(c) for every copy c in [0, count()) of this rank (local index: batch-wide first() + c),
  // over the threads; returns when all are done.
  void ForEach(const std::function<void(int c)>& task);

  // out (m) = the sum over all copies of the columns of `partials` (m x count(): column c is copy
  // first() + c's), added in copy order, on every rank.
  void Sum(const Eigen::Ref<const Mat>& partials, Eigen::Ref<Vec> out);
  // The same for one value per copy.
  double Sum(const Eigen::Ref<const Vec>& partials);
  // out = p_0, then out = add(out, p_c) for c = 1, ..., N-1 in copy order, on every rank: `add`
  // combines the result so far with copy c's column (both m long) into its first argument.
  using Combine = std::function<void(Eigen::Ref<Vec> so_far, const Eigen::Ref<const Vec>& next)>;
  void Fold(const Eigen::Ref<const Mat>& partials, const Combine& add, Eigen::Ref<Vec> out);

  // Seconds spent inside ForEach so far (the per-copy work, over the threads).
  double for_each_seconds() const { return for_each_seconds_; }
  // What this rank has exchanged so far: seconds inside the exchanges and their additions (0 on one
  // rank, waiting for the other ranks included), the reductions (Sum and Fold calls over several ranks), and the
  // doubles it sent in them (to the next rank of the chain, as broadcast root, or its copies'
  // partials to the gather).
  double comm_seconds() const { return comm_seconds_; }
  int64_t reductions() const { return reductions_; }
  int64_t doubles_sent() const { return doubles_sent_; }

 private:
  // Fold and Sum: in this rank alone, gathered or chained; `segment` > 0 passes the chain in segments
  // of that many doubles (for element-wise adds only).
  void Reduce(const Eigen::Ref<const Mat>& partials, const Combine& add, int segment, Eigen::Ref<Vec> out);
  void Gathered(const Eigen::Ref<const Mat>& partials, const Combine& add, Eigen::Ref<Vec> out);
  void Chained(const Eigen::Ref<const Mat>& partials, const Combine& add, int segment, Eigen::Ref<Vec> out);

  Comm* comm_;
  std::unique_ptr<ThreadPool> pool_;
  int num_copies_, first_, count_;
  Vec one_;
  std::vector<double> mine_, all_;   // the gather's buffers
  std::vector<int> gather_counts_;
  double comm_seconds_ = 0, for_each_seconds_ = 0;
  int64_t reductions_ = 0, doubles_sent_ = 0;
};

}  // namespace thor::algos

#endif  // THOR_ALGOS_COPY_SUM_H_
