// Finite discounted MDPs in the paper's cost convention (section 2 of thor_paper.tex): exact policy
// evaluation, Q-values, value iteration, policy iteration, greedy policies and cost shaping.
//
// Conventions (theory lab only; the rest of THOR-cpp speaks rewards, cost = -reward):
//   * the MDP *minimises* the expected discounted cost V^pi(s) = E[sum_t gamma^t c(s_t, a_t) | s_0 = s];
//   * c(s, a) is the mean cost \bar c(s, a) (a matrix S x A);
//   * transitions are one dense S x S matrix per action: transitions[a](s, s') = P(s' | s, a);
//   * J(pi) = sum_s initial(s) V^pi(s) (the paper's J with initial distribution v).
// Dense Eigen throughout: meant for S up to about a thousand states.
#ifndef THOR_TABULAR_FINITE_MDP_H_
#define THOR_TABULAR_FINITE_MDP_H_

#include <string>
#include <vector>

#include "thor/core/types.h"

namespace thor::tabular {

// Tolerance on |sum_s' P(s'|s,a) - 1| and on initial-distribution sums accepted by Validate.
inline constexpr double kProbabilityTolerance = 1e-9;

struct FiniteMdp {
  std::vector<Mat> transitions;  // one S x S row-stochastic matrix per action
  Mat costs;                     // S x A mean costs c(s, a)
  double discount = 0.9;         // gamma in [0, 1)
  Vec initial;                   // S initial distribution v (sums to 1)

  int num_states() const { return static_cast<int>(costs.rows()); }
  int num_actions() const { return static_cast<int>(costs.cols()); }

  // Checks sizes, finiteness, gamma in [0, 1), non-negative probabilities and rows/initial summing to
  // 1 within kProbabilityTolerance. On failure writes a message naming the entry to *error.
  bool Validate(std::string* error) const;
};

// Throws thor::Error with Validate's message if the MDP is invalid.
void RequireValid(const FiniteMdp& mdp);

// A deterministic stationary policy: action index per state.
using DeterministicPolicy = std::vector<int>;

// A stochastic stationary policy: S x A matrix, row s is pi(. | s).
Mat ToStochastic(const DeterministicPolicy& policy, int num_actions);

// Transition matrix P_pi (S x S) and cost vector c_pi (S) of a policy.
Mat PolicyTransitions(const FiniteMdp& mdp, const Mat& policy);
Vec PolicyCosts(const FiniteMdp& mdp, const Mat& policy);

// Exact policy evaluation: solves (I - gamma P_pi) V = c_pi by LU with partial pivoting.
Vec EvaluatePolicy(const FiniteMdp& mdp, const Mat& policy);
Vec EvaluatePolicy(const FiniteMdp& mdp, const DeterministicPolicy& policy);

// J(pi) = initial . V^pi.
double Performance(const FiniteMdp& mdp, const Vec& values);

// Q(s, a) = c(s, a) + gamma sum_s' P(s'|s,a) V(s') for any V (S x A).
Mat QValues(const FiniteMdp& mdp, const Vec& values);

// Greedy policy: argmin_a Q(s, a) for the given V. Ties go to the lowest action index; with
// V = oracle V^e this is the one-step greedy policy AggreVaTe(D) converges to (paper section 3).
DeterministicPolicy GreedyPolicy(const FiniteMdp& mdp, const Vec& values);

struct ValueIterationResult {
  Vec values;                  // final iterate
  DeterministicPolicy policy;  // greedy policy of `values`
  int iterations = 0;          // Bellman backups done
  double error_bound = 0.0;    // gamma/(1-gamma) * ||V_n - V_{n-1}||_inf >= ||V_n - V*||_inf
  bool converged = false;      // error_bound <= tolerance within max_iterations
};

// Value iteration from V = 0 until the a-posteriori bound gamma/(1-gamma) ||V_n - V_{n-1}|| is at
// most `tolerance` (or `max_iterations` backups).
ValueIterationResult ValueIteration(const FiniteMdp& mdp, double tolerance = 1e-10,
                                    int max_iterations = 100000);

struct OptimalSolution {
  Vec values;                  // V*
  Mat q_values;                // Q* (S x A)
  DeterministicPolicy policy;  // pi*, ties to the lowest action index
  int iterations = 0;          // policy-iteration sweeps
};

// Exact optimal values and policy by Howard policy iteration with exact evaluation (finite
// termination; a state switches action only if it improves Q by more than 1e-12 * (1 + |V|)).
OptimalSolution SolveOptimal(const FiniteMdp& mdp);

// Expected shaped costs of eq. 1 with potential Phi: c'(s, a) = c(s, a) + gamma E[Phi(s')] - Phi(s).
// For every policy V'^pi = V^pi - Phi (telescoping), so optimal policies and advantages are unchanged.
FiniteMdp ShapeCosts(const FiniteMdp& mdp, const Vec& potential);

// Largest |a_i - b_i|.
double MaxAbsDiff(const Vec& a, const Vec& b);

}  // namespace thor::tabular

#endif  // THOR_TABULAR_FINITE_MDP_H_
