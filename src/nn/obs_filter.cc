#include "thor/nn/obs_filter.h"

#include "thor/core/check.h"

namespace thor::nn {

ObsFilter::ObsFilter(int dim, double clip)
    : mean_(Vec::Zero(dim)), m2_(Vec::Zero(dim)), clip_(clip), inv_std_(Vec::Ones(dim)) {}

Vec ObsFilter::Std() const {
  if (count_ < 2) return Vec::Ones(dim());
  return (m2_ / double(count_ - 1)).cwiseSqrt();
}

void ObsFilter::Refresh() { inv_std_ = (Std().array() + 1e-8).inverse(); }

void ObsFilter::SetState(int64_t count, const Eigen::Ref<const Vec>& mean, const Eigen::Ref<const Vec>& m2) {
  THOR_CHECK_EQ(mean.size(), m2.size());
  count_ = count;
  mean_ = mean;
  m2_ = m2;
  Refresh();
}

void ObsFilter::Update(const Eigen::Ref<const Mat>& x) {
  THOR_CHECK_EQ(x.rows(), dim());
  for (Index j = 0; j < x.cols(); ++j) {
    ++count_;
    for (Index i = 0; i < x.rows(); ++i) {
      const double delta = x(i, j) - mean_[i];
      mean_[i] += delta / double(count_);
      m2_[i] += delta * (x(i, j) - mean_[i]);
    }
  }
  Refresh();
}

void ObsFilter::Merge(const ObsFilter& other) {
  THOR_CHECK_EQ(other.dim(), dim());
  if (other.count_ == 0) return;
  if (count_ == 0) {
    SetState(other.count_, other.mean_, other.m2_);
    return;
  }
  const double na = double(count_), nb = double(other.count_), n = na + nb;
  const Vec delta = other.mean_ - mean_;
  mean_ += delta * (nb / n);
  m2_ += other.m2_ + delta.cwiseProduct(delta) * (na * nb / n);
  count_ += other.count_;
  Refresh();
}

void ObsFilter::Apply(const Eigen::Ref<const Mat>& x, Eigen::Ref<Mat> out) const {
  THOR_CHECK_EQ(x.rows(), dim());
  for (Index j = 0; j < x.cols(); ++j)
    out.col(j) = ((x.col(j) - mean_).array() * inv_std_.array()).max(-clip_).min(clip_);
}

}  // namespace thor::nn
