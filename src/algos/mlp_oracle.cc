#include "thor/algos/mlp_oracle.h"

#include <utility>

#include "thor/core/check.h"

namespace thor::algos {

MlpOracle::MlpOracle(nn::Mlp net, Vec input_mean, Vec input_std, double target_mean,
                     double target_scale, int horizon, bool time_input)
    : net_(std::move(net)),
      input_mean_(std::move(input_mean)),
      input_std_(std::move(input_std)),
      target_mean_(target_mean),
      target_scale_(target_scale),
      horizon_(horizon),
      time_input_(time_input) {
  THOR_CHECK_EQ(input_mean_.size(), input_std_.size());
  THOR_CHECK_EQ(net_.in_dim(), input_mean_.size());
  THOR_CHECK_EQ(net_.out_dim(), 1);
  THOR_CHECK_GT(horizon_, 0);
  THOR_CHECK((input_std_.array() > 0).all());
}

void MlpOracle::Features(const Eigen::Ref<const Mat>& raw_obs, const Eigen::Ref<const IVec>& time_steps,
                         Eigen::Ref<Mat> features) const {
  const Index d = obs_dim();
  THOR_CHECK_EQ(raw_obs.rows(), d);
  THOR_CHECK_EQ(time_steps.size(), raw_obs.cols());
  THOR_CHECK_EQ(features.rows(), d + 1);
  THOR_CHECK_EQ(features.cols(), raw_obs.cols());
  features.topRows(d) = raw_obs;
  features.row(d) = time_steps.cast<double>().transpose();
  features = (features.colwise() - input_mean_).array().colwise() / input_std_.array();
  if (!time_input_) features.row(d).setZero();
}

void MlpOracle::Values(const Eigen::Ref<const Mat>& raw_obs, const Eigen::Ref<const IVec>& time_steps,
                       Eigen::Ref<Vec> out) const {
  THOR_CHECK_EQ(out.size(), raw_obs.cols());
  Mat features(obs_dim() + 1, raw_obs.cols());
  Features(raw_obs, time_steps, features);
  // columns are independent, so the result does not depend on the batching
  const Mat net_out = net_.Predict(features);
  for (Index j = 0; j < out.size(); ++j)
    out(j) = time_steps(j) >= horizon_ ? 0.0 : target_mean_ + target_scale_ * net_out(0, j);
}

}  // namespace thor::algos
