#include "thor/tabular/delayed_cost_mdp.h"

#include <cmath>

#include "thor/core/error.h"

namespace thor::tabular {

bool DelayedCostConfig::Validate(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (horizon_k < 1 || horizon_k > 16)
    return fail(Str("delayed-cost MDP: k must be in [1, 16], got ", horizon_k));
  if (!(discount >= 0.0 && discount < 1.0))
    return fail(Str("delayed-cost MDP: gamma must be in [0, 1), got ", discount));
  if (!(eps > 0.0 && std::isfinite(eps)))
    return fail(Str("delayed-cost MDP: eps must be finite and > 0, got ", eps));
  if (!(delta > 0.0 && delta < 2.0 * eps))
    return fail(Str("delayed-cost MDP: delta must be in (0, 2 eps), got ", delta));
  return true;
}

DelayedCostMdp MakeDelayedCostMdp(const DelayedCostConfig& config) {
  std::string error;
  if (!config.Validate(&error)) throw Error(error);
  const int k = config.horizon_k, n = 1 << k;
  const double gamma = config.discount;
  DelayedCostMdp out;
  out.cost = 2.0 * config.eps - config.delta;
  FiniteMdp& mdp = out.mdp;
  mdp.discount = gamma;
  mdp.transitions.assign(2, Mat::Zero(n, n));
  mdp.costs.resize(n, 2);
  out.oracle.resize(n);
  for (int b = 0; b < n; ++b) {
    // bit j - 1 of b is b_j; the step pays C b_1 and shifts the register down
    const bool due = (b & 1) != 0;
    mdp.costs.row(b).setConstant(due ? out.cost : 0.0);
    const int shifted = b >> 1;
    mdp.transitions[0](b, shifted) = 1.0;
    mdp.transitions[1](b, shifted | (1 << (k - 1))) = 1.0;
    // V*(b) = C sum_j b_j gamma^(j-1); the oracle errs by -eps when b_1 = 1, else by +eps
    double v_star = 0.0;
    for (int j = 0; j < k; ++j)
      if (b & (1 << j)) v_star += out.cost * std::pow(gamma, j);
    out.oracle(b) = due ? v_star - config.eps : v_star + config.eps;
  }
  mdp.initial = Vec::Zero(n);
  mdp.initial(0) = 1.0;
  RequireValid(mdp);
  return out;
}

}  // namespace thor::tabular
