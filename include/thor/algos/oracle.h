// The oracle V^e(s, t): an estimate of the expert's reward-to-go from raw observation s at step t
// (docs/method.md §3 and §8). Reward convention, as everywhere in THOR-cpp: V^e is a reward-to-go, the
// paper's cost-to-go is -V^e. THOR shapes rewards with it (eq. 1); TRPO-GAE is the V^e = 0 limit.
//
// The oracle is fixed during policy search and sees RAW observations (never the policy's filtered
// ones) plus the step index; any normalisation of its inputs is the oracle's own business.
#ifndef THOR_ALGOS_ORACLE_H_
#define THOR_ALGOS_ORACLE_H_

#include <memory>
#include <string>

#include "thor/core/types.h"
#include "thor/envs/return_range.h"

namespace thor::algos {

class CostToGoOracle {
 public:
  virtual ~CostToGoOracle() = default;

  // Writes V^e(raw_obs.col(j), time_steps[j]) to out[j] for every column j.
  // raw_obs is obs_dim() x n; time_steps and out have n entries. Must be deterministic and must not
  // depend on how the columns are batched (the policy search calls it on whole batches).
  virtual void Values(const Eigen::Ref<const Mat>& raw_obs, const Eigen::Ref<const IVec>& time_steps,
                      Eigen::Ref<Vec> out) const = 0;
  // Dimension of the raw observations it accepts.
  virtual int obs_dim() const = 0;
};

// V^e = 0 everywhere: THOR with it is TRPO-GAE (for k >= H).
class ZeroOracle final : public CostToGoOracle {
 public:
  explicit ZeroOracle(int obs_dim) : obs_dim_(obs_dim) {}
  void Values(const Eigen::Ref<const Mat>& raw_obs, const Eigen::Ref<const IVec>& time_steps,
              Eigen::Ref<Vec> out) const override;
  int obs_dim() const override { return obs_dim_; }

 private:
  int obs_dim_;
};

// Another oracle's values clipped to the task's return range from each step (envs/return_range.h): a
// value outside it is wrong for every policy, whichever the expert. A network oracle extrapolates past
// it on states its demonstrations never visit (docs/results/fig2b-diagnosis: negative values of a
// sparse task's success probability). `base` must outlive it; steps t >= H get the range at H, {0}.
class ClippedOracle final : public CostToGoOracle {
 public:
  ClippedOracle(const CostToGoOracle* base, envs::ReturnRange range);
  void Values(const Eigen::Ref<const Mat>& raw_obs, const Eigen::Ref<const IVec>& time_steps,
              Eigen::Ref<Vec> out) const override;
  int obs_dim() const override { return base_->obs_dim(); }

 private:
  const CostToGoOracle* base_;
  envs::ReturnRange range_;
};

// `base` clipped to the return range of task `spec` with time limit `horizon` and `discount` (the
// key oracle_clip). Throws thor::Error naming the task when it declares no finite reward bound, where
// the clip would never act.
ClippedOracle ClipToReturnRange(const CostToGoOracle* base, const envs::EnvSpec& spec, int horizon, double discount);

// Loads an oracle written by `thor oracle` from `path`. Throws thor::Error naming the path and the
// problem (missing, truncated, corrupt, wrong version). Defined with the oracle file
// (thor/algos/oracle_file.h).
std::unique_ptr<CostToGoOracle> LoadOracle(const std::string& path);

}  // namespace thor::algos

#endif  // THOR_ALGOS_ORACLE_H_
