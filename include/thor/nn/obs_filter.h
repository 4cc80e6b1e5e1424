// Running observation filter (the TRPO-GAE code base's ZFilter, docs/method.md §7): keeps the running
// mean and variance of every observation seen (Welford's algorithm, updated column by column in order)
// and maps x to clip((x - mean) / (std + 1e-8), -clip, clip). The std is 1 until two observations
// were seen. The state is saved with the policy.
#ifndef THOR_NN_OBS_FILTER_H_
#define THOR_NN_OBS_FILTER_H_

#include <cstdint>

#include "thor/core/types.h"

namespace thor::nn {

class ObsFilter {
 public:
  ObsFilter() = default;
  ObsFilter(int dim, double clip = 5.0);

  int dim() const { return static_cast<int>(mean_.size()); }
  double clip() const { return clip_; }
  int64_t count() const { return count_; }
  const Vec& mean() const { return mean_; }
  const Vec& m2() const { return m2_; }  // sum of squared deviations
  Vec Std() const;
  // Restores a saved state.
  void SetState(int64_t count, const Eigen::Ref<const Vec>& mean, const Eigen::Ref<const Vec>& m2);

  // Adds every column of `x` (dim x n) to the statistics, in column order.
  void Update(const Eigen::Ref<const Mat>& x);
  // Adds another filter's statistics to these, as if its observations had been added after this
  // one's (Chan et al.'s pairwise update: the same bits whichever thread or rank computed either).
  void Merge(const ObsFilter& other);
  // Writes the filtered x to out (dim x n), with the current statistics.
  void Apply(const Eigen::Ref<const Mat>& x, Eigen::Ref<Mat> out) const;

 private:
  Vec mean_;
  Vec m2_;
  int64_t count_ = 0;
  double clip_ = 5.0;
  Vec inv_std_;  // cached 1 / (std + 1e-8)
  void Refresh();
};

}  // namespace thor::nn

#endif  // THOR_NN_OBS_FILTER_H_
