// The shared advantage math of THOR (docs/method.md §3-4), written once for every algorithm:
// TRPO-GAE is the k >= H, V^e = 0 limit and AggreVaTeD is k = 1 of the same functions.
//
// Paths are whole episodes s_0, a_0, r_0, ..., s_{T-1}, a_{T-1}, r_{T-1}, s_T with rewards (cost = -reward).
// Value vectors have T + 1 entries: the values at s_0 .. s_{T-1} and the value at the path end s_T, which
// is 0 for a finished path (terminated, or truncated at the horizon H, after which the value is 0).
#ifndef THOR_ALGOS_ADVANTAGE_H_
#define THOR_ALGOS_ADVANTAGE_H_

#include <string>
#include <vector>

#include "thor/algos/copy_sum.h"
#include "thor/core/enum_names.h"
#include "thor/core/types.h"

namespace thor::algos {

// How the last term of the k-step window is formed (docs/method.md §4.2).
enum class Tail {
  kNone,    // r'_{t+m-1} - b_{t+m-1}: no bootstrap past the window (the paper's Q^{pi,k} - V^{pi,k})
  kCritic,  // the ordinary delta_{t+m-1}, bootstrapping from b(s_{t+m}) (the authors' code)
};


struct AdvantageConfig {
  double discount = 0.995;   // gamma
  double gae_lambda = 0.97;  // lambda
  int horizon_k = 1 << 30;   // truncation length k of the planning horizon; k >= T means none
  Tail tail = Tail::kNone;
};

// Eq. 1 (paper Alg. 1 line 6): r'_t = r_t + gamma * Ve(s_{t+1}, t+1) - Ve(s_t, t).
// `oracle_values` has T + 1 entries (the last is Ve at s_T: 0 for a finished path).
void ShapeRewards(const Eigen::Ref<const Vec>& rewards, const Eigen::Ref<const Vec>& oracle_values,
                  double discount, Eigen::Ref<Vec> shaped);

// Truncated GAE (paper eqs. 5-6, 9, 11, 13; docs/method.md §4) over one path, in O(T).
// `rewards` are the (shaped) rewards r'_0..r'_{T-1}; `values` the critic b at s_0..s_T (T + 1 entries,
// from before this iteration's refit). With m_t = min(k, T - t) and delta_t = r'_t + gamma b_{t+1} - b_t:
//   returns[t]    = G_t = sum_{i<m_t} gamma^i r'_{t+i}                (the critic's regression target)
//   advantages[t] = sum_{i<m_t} (gamma lambda)^i d_{t,i}, d = delta except the window's last term (tail).
void TruncatedAdvantage(const Eigen::Ref<const Vec>& rewards, const Eigen::Ref<const Vec>& values,
                        const AdvantageConfig& config, Eigen::Ref<Vec> advantages,
                        Eigen::Ref<Vec> returns);

// Shifts and scales `x` to mean 0 and standard deviation 1 (population std; unchanged scale if the
// std is below 1e-8, so that a constant batch gives zeros rather than NaN).
void Standardize(Eigen::Ref<Vec> x);
// The same over a batch held in pieces (one per env copy of this rank); the mean and the std are
// sums over every copy, added in copy order by `sum`.
void Standardize(std::vector<Vec>* pieces, CopySum* sum);

}  // namespace thor::algos

namespace thor {
template <>
struct EnumTable<algos::Tail> {
  static constexpr const char* kWhat = "tail";
  static constexpr std::array<std::pair<algos::Tail, const char*>, 2> kNames{
      {{algos::Tail::kNone, "none"}, {algos::Tail::kCritic, "critic"}}};
};
}  // namespace thor

#endif  // THOR_ALGOS_ADVANTAGE_H_
