// A delayed-cost MDP on which both k-step bounds are attained (up to delta): the receding-horizon
// lookahead policy pays 2 gamma^k eps / (1 - gamma) and so exceeds Theorem 2's
// 2 gamma^k eps / (1 - gamma^k), which therefore holds only for the stationary minimiser of eq. 6.
// (Not from the paper; built for this project to show the gap between the two bounds.)
//
// The state is a register of k pending-cost bits b_1..b_k (2^k states, index sum_j b_j 2^(j-1)):
// b_j = 1 means a cost C = 2 eps - delta falls due j - 1 steps from now. Every step pays C b_1 and
// shifts the register (b'_j = b_{j+1}); action a1 = 0 pushes b'_k = 0 (safe), a2 = 1 pushes
// b'_k = 1 (a cost k steps later). So V*(b) = C sum_j b_j gamma^(j-1) (pending costs, then always
// safe). Oracle: V^e(b) = V*(b) - eps if b_1 = 1, else V*(b) + eps (|V^e - V*| = eps).
//
// Why lookahead fails: within a k-step window every paid cost is already in the register, so the
// plan is judged by V^e at s_k, whose bits are the k planned actions. A plan starting with a2 and
// then safe ends at V^e = C - eps = eps - delta; every plan starting with a1 ends at V^e >= eps.
// So the lookahead takes a2 at every state and pays C per step from step k on:
// J = C gamma^k / (1 - gamma) = (2 eps - delta) gamma^k / (1 - gamma), while J(pi*) = 0.
// Theorem 2's premise (W_k^pi <= W_k^{pi*} at every state) forbids the lure wherever its k-step
// window would end on a register with a bit other than b_1 set, which the always-lure policy breaks;
// the stationary minimiser of eq. 6 found by exhaustive search meets the premise and stays within
// 2 gamma^k eps / (1 - gamma^k) (see the tests).
#ifndef THOR_TABULAR_DELAYED_COST_MDP_H_
#define THOR_TABULAR_DELAYED_COST_MDP_H_

#include <string>

#include "thor/core/types.h"
#include "thor/tabular/finite_mdp.h"

namespace thor::tabular {

struct DelayedCostConfig {
  int horizon_k = 2;      // register length = the lookahead horizon k, in [1, 16]
  double discount = 0.9;  // gamma in [0, 1)
  double eps = 0.5;       // oracle error, > 0
  double delta = 1e-3;    // C = 2 eps - delta, delta in (0, 2 eps)

  bool Validate(std::string* error) const;
};

struct DelayedCostMdp {
  FiniteMdp mdp;  // all mass on the empty register (state 0)
  Vec oracle;     // V^e
  double cost = 0;  // C
};

// Builds the MDP; throws thor::Error if the config is invalid.
DelayedCostMdp MakeDelayedCostMdp(const DelayedCostConfig& config);

}  // namespace thor::tabular

#endif  // THOR_TABULAR_DELAYED_COST_MDP_H_
