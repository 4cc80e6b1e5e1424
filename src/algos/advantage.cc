#include "thor/algos/advantage.h"

#include <cmath>

#include "thor/core/check.h"

namespace thor::algos {

void ShapeRewards(const Eigen::Ref<const Vec>& rewards, const Eigen::Ref<const Vec>& oracle_values,
                  double discount, Eigen::Ref<Vec> shaped) {
  const Index T = rewards.size();
  THOR_CHECK_EQ(oracle_values.size(), T + 1);
  THOR_CHECK_EQ(shaped.size(), T);
  for (Index t = 0; t < T; ++t)
    shaped[t] = rewards[t] + discount * oracle_values[t + 1] - oracle_values[t];
}

void TruncatedAdvantage(const Eigen::Ref<const Vec>& rewards, const Eigen::Ref<const Vec>& values,
                        const AdvantageConfig& config, Eigen::Ref<Vec> advantages,
                        Eigen::Ref<Vec> returns) {
  const Index T = rewards.size();
  THOR_CHECK_EQ(values.size(), T + 1);
  THOR_CHECK_EQ(advantages.size(), T);
  THOR_CHECK_EQ(returns.size(), T);
  const double gamma = config.discount;
  const double gl = config.discount * config.gae_lambda;
  const Index k = config.horizon_k;
  // weights of the term that leaves the window when it slides back by one step
  const double gl_k = std::pow(gl, static_cast<double>(std::min<Index>(k, T)));
  const double gamma_k = std::pow(gamma, static_cast<double>(std::min<Index>(k, T)));
  const double gl_km1 = std::pow(gl, static_cast<double>(std::min<Index>(k, T) - 1));

  // windowed sums by backward recursion: S_t = x_t + c S_{t+1} - c^k x_{t+k}, the last term only
  // while the window is cut by k (t + k < T); with k >= T this is the ordinary GAE recursion
  double adv_sum = 0.0, ret_sum = 0.0;
  for (Index t = T - 1; t >= 0; --t) {
    const double delta = rewards[t] + gamma * values[t + 1] - values[t];
    adv_sum = delta + gl * adv_sum;
    ret_sum = rewards[t] + gamma * ret_sum;
    if (t + k < T) {
      const double delta_out = rewards[t + k] + gamma * values[t + k + 1] - values[t + k];
      adv_sum -= gl_k * delta_out;
      ret_sum -= gamma_k * rewards[t + k];
    }
    returns[t] = ret_sum;
    advantages[t] = adv_sum;
    if (config.tail == Tail::kNone) {
      // drop the bootstrap gamma * b_{t+m} that the window's last delta carries
      const Index m = std::min<Index>(k, T - t);
      const double weight = (m == std::min<Index>(k, T)) ? gl_km1 : std::pow(gl, double(m - 1));
      advantages[t] -= weight * gamma * values[t + m];
    }
  }
}

void Standardize(Eigen::Ref<Vec> x) {
  if (x.size() == 0) return;
  std::vector<Vec> one{Vec(x)};
  CopySum serial(&SerialComm(), 1);
  Standardize(&one, &serial);
  x = one[0];
}

void Standardize(std::vector<Vec>* pieces, CopySum* sum) {
  const Index count = Index(pieces->size());
  Vec partial(count);
  for (Index c = 0; c < count; ++c) partial[c] = double((*pieces)[size_t(c)].size());
  const double n = sum->Sum(partial);
  if (n == 0) return;
  for (Index c = 0; c < count; ++c) partial[c] = (*pieces)[size_t(c)].sum();
  const double mean = sum->Sum(partial) / n;
  for (Index c = 0; c < count; ++c) {
    (*pieces)[size_t(c)].array() -= mean;
    partial[c] = (*pieces)[size_t(c)].squaredNorm();
  }
  const double std = std::sqrt(sum->Sum(partial) / n);
  if (std > 1e-8)
    for (Vec& x : *pieces) x /= std;
}

}  // namespace thor::algos
