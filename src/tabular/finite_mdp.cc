#include "thor/tabular/finite_mdp.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "thor/core/check.h"
#include "thor/core/error.h"
#include "thor/core/format.h"

namespace thor::tabular {
namespace {

}  // namespace

bool FiniteMdp::Validate(std::string* error) const {
  const Index s = costs.rows(), a = costs.cols();
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (s < 1) return fail(Str("MDP: number of states must be >= 1, got ", s));
  if (a < 1) return fail(Str("MDP: number of actions must be >= 1, got ", a));
  if (!(discount >= 0.0 && discount < 1.0))
    return fail(Str("MDP: discount gamma must be in [0, 1), got ", FormatShort(discount)));
  if (!costs.allFinite()) return fail("MDP: costs must be finite");
  if (static_cast<Index>(transitions.size()) != a)
    return fail(Str("MDP: expected one transition matrix per action (", a, "), got ",
                    transitions.size()));
  for (Index act = 0; act < a; ++act) {
    const Mat& p = transitions[act];
    if (p.rows() != s || p.cols() != s)
      return fail(Str("MDP: transition matrix of action ", act, " must be ", s, " x ", s, ", got ",
                      p.rows(), " x ", p.cols()));
    for (Index row = 0; row < s; ++row) {
      for (Index col = 0; col < s; ++col) {
        const double v = p(row, col);
        if (!std::isfinite(v) || v < 0.0)
          return fail(Str("MDP: P(", col, " | state ", row, ", action ", act,
                          ") must be a finite probability >= 0, got ", FormatShort(v)));
      }
      const double sum = p.row(row).sum();
      if (std::abs(sum - 1.0) > kProbabilityTolerance)
        return fail(Str("MDP: transition row of state ", row, ", action ", act,
                        " sums to ", FormatShort(sum), ", expected 1"));
    }
  }
  if (initial.size() != s)
    return fail(Str("MDP: initial distribution must have ", s, " entries, got ", initial.size()));
  if (!initial.allFinite() || initial.minCoeff() < 0.0)
    return fail("MDP: initial distribution must be finite and >= 0");
  if (std::abs(initial.sum() - 1.0) > kProbabilityTolerance)
    return fail(Str("MDP: initial distribution sums to ", FormatShort(initial.sum()), ", expected 1"));
  return true;
}

void RequireValid(const FiniteMdp& mdp) {
  std::string error;
  if (!mdp.Validate(&error)) throw Error(error);
}

Mat ToStochastic(const DeterministicPolicy& policy, int num_actions) {
  Mat table = Mat::Zero(static_cast<Index>(policy.size()), num_actions);
  for (size_t s = 0; s < policy.size(); ++s) {
    THOR_CHECK_GE(policy[s], 0);
    THOR_CHECK_LT(policy[s], num_actions);
    table(static_cast<Index>(s), policy[s]) = 1.0;
  }
  return table;
}

Mat PolicyTransitions(const FiniteMdp& mdp, const Mat& policy) {
  const int s = mdp.num_states(), a = mdp.num_actions();
  THOR_CHECK_EQ(policy.rows(), s);
  THOR_CHECK_EQ(policy.cols(), a);
  Mat p_pi = Mat::Zero(s, s);
  // row s of P_pi = sum_a pi(a|s) P_a(s, .)
  for (int act = 0; act < a; ++act) {
    p_pi.noalias() += policy.col(act).asDiagonal() * mdp.transitions[act];
  }
  return p_pi;
}

Vec PolicyCosts(const FiniteMdp& mdp, const Mat& policy) {
  THOR_CHECK_EQ(policy.rows(), mdp.num_states());
  THOR_CHECK_EQ(policy.cols(), mdp.num_actions());
  return policy.cwiseProduct(mdp.costs).rowwise().sum();
}

Vec EvaluatePolicy(const FiniteMdp& mdp, const Mat& policy) {
  const int s = mdp.num_states();
  // (I - gamma P_pi) V = c_pi
  Mat system = Mat::Identity(s, s) - mdp.discount * PolicyTransitions(mdp, policy);
  const Vec c_pi = PolicyCosts(mdp, policy);
  return Eigen::PartialPivLU<Mat>(system).solve(c_pi);
}

Vec EvaluatePolicy(const FiniteMdp& mdp, const DeterministicPolicy& policy) {
  THOR_CHECK_EQ(static_cast<int>(policy.size()), mdp.num_states());
  return EvaluatePolicy(mdp, ToStochastic(policy, mdp.num_actions()));
}

double Performance(const FiniteMdp& mdp, const Vec& values) {
  THOR_CHECK_EQ(values.size(), mdp.initial.size());
  return mdp.initial.dot(values);
}

Mat QValues(const FiniteMdp& mdp, const Vec& values) {
  THOR_CHECK_EQ(values.size(), mdp.num_states());
  Mat q = mdp.costs;
  for (int act = 0; act < mdp.num_actions(); ++act) {
    q.col(act).noalias() += mdp.discount * (mdp.transitions[act] * values);
  }
  return q;
}

namespace {

// Lowest index among the minima of each row.
DeterministicPolicy RowArgmin(const Mat& q) {
  DeterministicPolicy policy(static_cast<size_t>(q.rows()));
  for (Index s = 0; s < q.rows(); ++s) {
    Index best = 0;
    for (Index act = 1; act < q.cols(); ++act) {
      if (q(s, act) < q(s, best)) best = act;
    }
    policy[static_cast<size_t>(s)] = static_cast<int>(best);
  }
  return policy;
}

}  // namespace

DeterministicPolicy GreedyPolicy(const FiniteMdp& mdp, const Vec& values) {
  return RowArgmin(QValues(mdp, values));
}

ValueIterationResult ValueIteration(const FiniteMdp& mdp, double tolerance, int max_iterations) {
  const int s = mdp.num_states(), a = mdp.num_actions();
  const double gamma = mdp.discount;
  ValueIterationResult result;
  Vec v = Vec::Zero(s), next(s);
  Mat q(s, a);
  // Bellman backups V <- min_a [c + gamma P_a V] until the a-posteriori bound meets the tolerance
  while (result.iterations < max_iterations) {
    q = mdp.costs;
    for (int act = 0; act < a; ++act) q.col(act).noalias() += gamma * (mdp.transitions[act] * v);
    next = q.rowwise().minCoeff();
    const double change = (next - v).cwiseAbs().maxCoeff();
    v.swap(next);
    ++result.iterations;
    result.error_bound = gamma == 0.0 ? 0.0 : gamma / (1.0 - gamma) * change;
    if (result.error_bound <= tolerance) {
      result.converged = true;
      break;
    }
  }
  result.values = v;
  result.policy = GreedyPolicy(mdp, v);
  return result;
}

OptimalSolution SolveOptimal(const FiniteMdp& mdp) {
  const int s = mdp.num_states();
  OptimalSolution out;
  // policy iteration from the greedy policy of V = 0
  out.policy = GreedyPolicy(mdp, Vec::Zero(s));
  constexpr int kMaxSweeps = 10000;
  for (out.iterations = 1; out.iterations <= kMaxSweeps; ++out.iterations) {
    out.values = EvaluatePolicy(mdp, out.policy);
    out.q_values = QValues(mdp, out.values);
    bool changed = false;
    for (int st = 0; st < s; ++st) {
      const double current = out.q_values(st, out.policy[st]);
      const double threshold = 1e-12 * (1.0 + std::abs(out.values(st)));
      int best = out.policy[st];
      for (int act = 0; act < mdp.num_actions(); ++act) {
        if (out.q_values(st, act) < current - threshold &&
            out.q_values(st, act) < out.q_values(st, best))
          best = act;
      }
      if (best != out.policy[st]) {
        out.policy[st] = best;
        changed = true;
      }
    }
    if (!changed) break;
  }
  THOR_CHECK_LE(out.iterations, kMaxSweeps);
  // report the lowest-index minimiser of Q* so ties are broken as GreedyPolicy does
  out.policy = RowArgmin(out.q_values);
  return out;
}

FiniteMdp ShapeCosts(const FiniteMdp& mdp, const Vec& potential) {
  THOR_CHECK_EQ(potential.size(), mdp.num_states());
  FiniteMdp shaped = mdp;
  // eq. 1 in expectation: c'(s,a) = c(s,a) + gamma E_{s'~P_sa} Phi(s') - Phi(s)
  for (int act = 0; act < mdp.num_actions(); ++act) {
    shaped.costs.col(act) += mdp.discount * (mdp.transitions[act] * potential) - potential;
  }
  return shaped;
}

double MaxAbsDiff(const Vec& a, const Vec& b) {
  THOR_CHECK_EQ(a.size(), b.size());
  return a.size() == 0 ? 0.0 : (a - b).cwiseAbs().maxCoeff();
}

}  // namespace thor::tabular
