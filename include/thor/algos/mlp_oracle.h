// The network oracle V^e(s, t) = target_mean + target_scale * net(standardised (s, t)): what the oracle
// fit (algos/oracle_fit.h) produces and the oracle file (algos/oracle_file.h) stores. The network is
// an nn::Mlp with obs_dim + 1 inputs and one linear output; the input standardisation and the target
// scale are fixed when the oracle is made.
#ifndef THOR_ALGOS_MLP_ORACLE_H_
#define THOR_ALGOS_MLP_ORACLE_H_

#include "thor/algos/oracle.h"
#include "thor/core/types.h"
#include "thor/nn/mlp.h"

namespace thor::algos {

// V^e as a network on standardised (raw observation, t); 0 for t >= horizon (docs/method.md §1.2). Without the
// time input (`time_input` false) the t feature is held at 0, so V^e is a function of the state alone,
// the stationary V^e of the paper: the network keeps its obs_dim + 1 inputs, the last one unused.
class MlpOracle final : public CostToGoOracle {
 public:
  MlpOracle() = default;
  MlpOracle(nn::Mlp net, Vec input_mean, Vec input_std, double target_mean, double target_scale,
            int horizon, bool time_input = true);

  void Values(const Eigen::Ref<const Mat>& raw_obs, const Eigen::Ref<const IVec>& time_steps,
              Eigen::Ref<Vec> out) const override;
  int obs_dim() const override { return static_cast<int>(input_mean_.size()) - 1; }

  // Standardised network inputs (obs_dim + 1 rows) for raw observations and step indices.
  void Features(const Eigen::Ref<const Mat>& raw_obs, const Eigen::Ref<const IVec>& time_steps,
                Eigen::Ref<Mat> features) const;

  const nn::Mlp& net() const { return net_; }
  nn::Mlp& mutable_net() { return net_; }
  const Vec& input_mean() const { return input_mean_; }
  const Vec& input_std() const { return input_std_; }
  double target_mean() const { return target_mean_; }
  double target_scale() const { return target_scale_; }
  int horizon() const { return horizon_; }
  bool time_input() const { return time_input_; }

 private:
  nn::Mlp net_;
  Vec input_mean_;  // obs_dim + 1 (the last entry is for t)
  Vec input_std_;
  double target_mean_ = 0.0;   // V = target_mean + target_scale * net output
  double target_scale_ = 1.0;
  int horizon_ = 0;
  bool time_input_ = true;
};

// The form's name as reports print it: "time-input" (V^e(s, t)) or "stationary" (V^e(s)).
inline const char* OracleFormName(bool time_input) { return time_input ? "time-input" : "stationary"; }

}  // namespace thor::algos

#endif  // THOR_ALGOS_MLP_ORACLE_H_
