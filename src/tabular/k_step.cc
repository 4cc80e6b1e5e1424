#include "thor/tabular/k_step.h"

#include <cmath>

#include "thor/core/check.h"
#include "thor/core/error.h"

namespace thor::tabular {
namespace {

void RequireHorizon(int horizon_k) {
  Require(horizon_k >= 1, Str("k-step horizon k must be >= 1, got ", horizon_k));
}

void RequireOracle(const FiniteMdp& mdp, const Vec& oracle) {
  Require(oracle.size() == mdp.num_states(),
          Str("oracle V^e must have one value per state (", mdp.num_states(), "), got ",
              oracle.size()));
  Require(oracle.allFinite(), "oracle V^e must be finite");
}

// Rows of every P_a stored as contiguous columns: column s * A + a holds P(. | s, a).
class RowTable {
 public:
  explicit RowTable(const FiniteMdp& mdp)
      : num_actions_(mdp.num_actions()), rows_(mdp.num_states(), mdp.num_states() * num_actions_) {
    for (int s = 0; s < mdp.num_states(); ++s)
      for (int a = 0; a < num_actions_; ++a)
        rows_.col(s * num_actions_ + a) = mdp.transitions[a].row(s).transpose();
  }
  double Expect(int s, int a, const Vec& values) const {
    return rows_.col(s * num_actions_ + a).dot(values);
  }

 private:
  int num_actions_;
  Mat rows_;
};

// W_k of a deterministic policy with the precomputed row table; `scratch` has size S.
void DeterministicObjective(const FiniteMdp& mdp, const RowTable& table,
                            const DeterministicPolicy& policy, const Vec& oracle, int horizon_k,
                            Vec* out, Vec* scratch) {
  const int n = mdp.num_states();
  // W_0 = V^e; W_{j+1}(s) = c(s, pi(s)) + gamma P_{s pi(s)} W_j
  *out = oracle;
  for (int j = 0; j < horizon_k; ++j) {
    for (int s = 0; s < n; ++s) {
      (*scratch)(s) = mdp.costs(s, policy[s]) + mdp.discount * table.Expect(s, policy[s], *out);
    }
    out->swap(*scratch);
  }
}

}  // namespace

Vec KStepObjective(const FiniteMdp& mdp, const Mat& policy, const Vec& oracle, int horizon_k) {
  RequireHorizon(horizon_k);
  RequireOracle(mdp, oracle);
  const Mat p_pi = PolicyTransitions(mdp, policy);
  const Vec c_pi = PolicyCosts(mdp, policy);
  // W_0 = V^e; W_{j+1} = c_pi + gamma P_pi W_j
  Vec w = oracle;
  for (int j = 0; j < horizon_k; ++j) {
    Vec next = c_pi;
    next.noalias() += mdp.discount * (p_pi * w);
    w.swap(next);
  }
  return w;
}

Vec KStepObjective(const FiniteMdp& mdp, const DeterministicPolicy& policy, const Vec& oracle,
                   int horizon_k) {
  THOR_CHECK_EQ(static_cast<int>(policy.size()), mdp.num_states());
  return KStepObjective(mdp, ToStochastic(policy, mdp.num_actions()), oracle, horizon_k);
}

Vec KStepOptimalValues(const FiniteMdp& mdp, const Vec& oracle, int horizon_k) {
  RequireHorizon(horizon_k);
  RequireOracle(mdp, oracle);
  // U_0 = V^e; U_j = min_a [c + gamma P_a U_{j-1}]
  Vec u = oracle;
  for (int j = 0; j < horizon_k; ++j) u = QValues(mdp, u).rowwise().minCoeff();
  return u;
}

DeterministicPolicy LookaheadPolicy(const FiniteMdp& mdp, const Vec& oracle, int horizon_k) {
  RequireHorizon(horizon_k);
  RequireOracle(mdp, oracle);
  // first action of the k-step DP: greedy with respect to U_{k-1}
  const Vec u = horizon_k == 1 ? oracle : KStepOptimalValues(mdp, oracle, horizon_k - 1);
  return GreedyPolicy(mdp, u);
}

StationaryResult StationaryKStepPolicy(const FiniteMdp& mdp, const Vec& oracle, int horizon_k,
                                       const Vec& weights, const StationaryOptions& options) {
  RequireHorizon(horizon_k);
  RequireOracle(mdp, oracle);
  const int n = mdp.num_states(), num_actions = mdp.num_actions();
  Require(weights.size() == n,
          Str("state weighting must have ", n, " entries, got ", weights.size()));
  Require(weights.allFinite() && weights.minCoeff() >= 0.0 &&
              std::abs(weights.sum() - 1.0) <= kProbabilityTolerance,
          Str("state weighting must be >= 0 and sum to 1, got sum ", weights.sum()));
  const RowTable table(mdp);
  Vec w(n), scratch(n);
  StationaryResult result;

  if (options.method == StationaryMethod::kExhaustive) {
    // count A^S, refusing when it passes the limit
    uint64_t count = 1;
    for (int s = 0; s < n; ++s) {
      Require(count <= options.max_policies / static_cast<uint64_t>(num_actions),
              Str("exhaustive stationary search: A^S = ", num_actions, "^", n,
                  " deterministic policies exceed the limit ", options.max_policies,
                  "; use local search"));
      count *= static_cast<uint64_t>(num_actions);
    }
    // enumerate policies in lexicographic order (odometer, last state fastest)
    DeterministicPolicy policy(static_cast<size_t>(n), 0);
    double best = 0.0;
    for (uint64_t i = 0; i < count; ++i) {
      DeterministicObjective(mdp, table, policy, oracle, horizon_k, &w, &scratch);
      const double value = weights.dot(w);
      if (i == 0 || value < best) {
        best = value;
        result.policy = policy;
      }
      for (int s = n - 1; s >= 0; --s) {
        if (++policy[s] < num_actions) break;
        policy[s] = 0;
      }
    }
    result.policies_evaluated = count;
    result.exact = true;
  } else {
    // local search from the lookahead policy: best single-state change while it strictly helps
    result.policy = LookaheadPolicy(mdp, oracle, horizon_k);
    DeterministicObjective(mdp, table, result.policy, oracle, horizon_k, &w, &scratch);
    double best = weights.dot(w);
    result.policies_evaluated = 1;
    for (int pass = 0; pass < options.max_local_passes; ++pass) {
      bool improved = false;
      for (int s = 0; s < n; ++s) {
        const int current = result.policy[s];
        int best_action = current;
        double best_here = best;
        for (int a = 0; a < num_actions; ++a) {
          if (a == current) continue;
          result.policy[s] = a;
          DeterministicObjective(mdp, table, result.policy, oracle, horizon_k, &w, &scratch);
          ++result.policies_evaluated;
          const double value = weights.dot(w);
          if (value < best_here - 1e-12 * (1.0 + std::abs(best_here))) {
            best_here = value;
            best_action = a;
          }
        }
        result.policy[s] = best_action;
        if (best_action != current) {
          best = best_here;
          improved = true;
        }
      }
      if (!improved) break;
    }
    result.exact = false;
  }
  DeterministicObjective(mdp, table, result.policy, oracle, horizon_k, &w, &scratch);
  result.objective = w;
  result.weighted_objective = weights.dot(w);
  return result;
}

bool BeatsInKStepObjective(const FiniteMdp& mdp, const DeterministicPolicy& policy,
                           const DeterministicPolicy& reference, const Vec& oracle, int horizon_k,
                           double tolerance) {
  const Vec mine = KStepObjective(mdp, policy, oracle, horizon_k);
  const Vec theirs = KStepObjective(mdp, reference, oracle, horizon_k);
  return ((mine - theirs).array() <= tolerance).all();
}

double StationaryBound(double discount, int horizon_k, double eps) {
  const double gk = std::pow(discount, horizon_k);
  return 2.0 * gk * eps / (1.0 - gk);
}

double LookaheadBound(double discount, int horizon_k, double eps) {
  return 2.0 * std::pow(discount, horizon_k) * eps / (1.0 - discount);
}

}  // namespace thor::tabular
