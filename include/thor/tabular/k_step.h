// The k-step objective of the paper (eq. 6) and the two k-step policies built on an oracle V^e.
//
// k-step objective (eq. 6). For a stationary policy pi, a horizon k >= 1 and an oracle V^e,
//     W_k^pi(s) = E[ sum_{i=0}^{k-1} gamma^i c(s_i, a_i) + gamma^k V^e(s_k) | s_0 = s, a_i ~ pi(.|s_i) ],
// computed exactly by the backward recursion W_0 = V^e, W_{j+1} = c_pi + gamma P_pi W_j.
// Eq. 6 subtracts V^e(s) from this (the k-step disadvantage); that term does not depend on pi, so it
// changes neither minimisers nor comparisons between policies, and the functions below omit it.
// Under a state weighting nu (non-negative, summing to 1) the scalar objective is nu . W_k^pi.
// Note that W_k^pi runs the *same* pi for all k steps.
//
// (a) Receding-horizon lookahead policy. U_0 = V^e, U_j(s) = min_a [c(s,a) + gamma P_sa U_{j-1}],
//     and pi_look(s) = argmin_a [c(s,a) + gamma P_sa U_{k-1}] (the first action of a k-step
//     finite-horizon DP with terminal value V^e), re-planned at every state. Always exact (it is a DP).
//     Known bound: ||V^pi_look - V*|| <= 2 gamma^k eps / (1 - gamma) when ||V^e - V*||_inf <= eps.
//     At k = 1 it is the one-step greedy policy of V^e.
//
// (b) Stationary k-step policy: a deterministic stationary pi minimising nu . W_k^pi.
//     * kExhaustive enumerates all A^S deterministic policies: exact over deterministic stationary
//       policies (ties to the first policy in lexicographic order of (pi(0), pi(1), ...)). At k = 1
//       the objective is linear in the policy table, so the deterministic minimiser is also the
//       minimiser over stochastic policies. For k >= 2 W_k^pi is a polynomial of degree k in the
//       table, and a stochastic policy can in general do strictly better; exhaustive search does not
//       cover that. Refused (thor::Error) when A^S exceeds max_policies.
//     * kLocalSearch changes one state's action at a time while nu . W_k strictly decreases,
//       starting from the lookahead policy. Not exact: a local minimum under single-state changes.
//     Theorem 2 (2 gamma^k eps / (1 - gamma^k)) needs pi to beat pi* in the k-step objective at
//     every state: W_k^pi(s) <= W_k^{pi*}(s) for all s. `theorem2_condition` reports whether the
//     found policy satisfies that; when it does, the bound is a theorem and must hold.
#ifndef THOR_TABULAR_K_STEP_H_
#define THOR_TABULAR_K_STEP_H_

#include <cstdint>

#include "thor/core/types.h"
#include "thor/tabular/finite_mdp.h"

namespace thor::tabular {

// W_k^pi for every state (see above); k >= 1 (thor::Error otherwise), oracle of size S.
Vec KStepObjective(const FiniteMdp& mdp, const Mat& policy, const Vec& oracle, int horizon_k);
Vec KStepObjective(const FiniteMdp& mdp, const DeterministicPolicy& policy, const Vec& oracle,
                   int horizon_k);

// U_k: the optimal k-step finite-horizon cost with terminal value V^e (a lower bound on W_k^pi(s)
// for every policy, stationary or not, at every state).
Vec KStepOptimalValues(const FiniteMdp& mdp, const Vec& oracle, int horizon_k);

// The receding-horizon lookahead policy (a); ties to the lowest action index.
DeterministicPolicy LookaheadPolicy(const FiniteMdp& mdp, const Vec& oracle, int horizon_k);

enum class StationaryMethod { kExhaustive, kLocalSearch };

struct StationaryOptions {
  StationaryMethod method = StationaryMethod::kExhaustive;  // see the header block
  uint64_t max_policies = uint64_t{1} << 20;                // kExhaustive refuses larger A^S
  int max_local_passes = 1000;                               // kLocalSearch sweeps over the states
};

struct StationaryResult {
  DeterministicPolicy policy;      // the minimiser found
  Vec objective;                   // W_k^pi per state
  double weighted_objective = 0;   // nu . W_k^pi
  uint64_t policies_evaluated = 0; // objective evaluations done
  bool exact = false;              // true for kExhaustive (exact over deterministic policies)
};

// The stationary k-step policy (b) under state weighting `weights` (size S, >= 0, sum 1).
StationaryResult StationaryKStepPolicy(const FiniteMdp& mdp, const Vec& oracle, int horizon_k,
                                       const Vec& weights, const StationaryOptions& options = {});

// Whether W_k^pi(s) <= W_k^{reference}(s) + tolerance at every state (Theorem 2's premise with
// reference = pi*).
bool BeatsInKStepObjective(const FiniteMdp& mdp, const DeterministicPolicy& policy,
                           const DeterministicPolicy& reference, const Vec& oracle, int horizon_k,
                           double tolerance = 1e-12);

// The two bounds for ||V^e - V*||_inf <= eps: 2 gamma^k eps / (1 - gamma^k) (Theorem 2, stationary)
// and 2 gamma^k eps / (1 - gamma) (receding-horizon lookahead).
double StationaryBound(double discount, int horizon_k, double eps);
double LookaheadBound(double discount, int horizon_k, double eps);

}  // namespace thor::tabular

#endif  // THOR_TABULAR_K_STEP_H_
