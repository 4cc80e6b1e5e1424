#include "thor/tabular/garnet.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "thor/core/check.h"
#include "thor/core/error.h"

namespace thor::tabular {

bool GarnetConfig::Validate(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (num_states < 1) return fail(Str("garnet: number of states must be >= 1, got ", num_states));
  if (num_actions < 1)
    return fail(Str("garnet: number of actions must be >= 1, got ", num_actions));
  if (branching < 1 || branching > num_states)
    return fail(Str("garnet: branching must be in [1, ", num_states, "], got ", branching));
  if (!(discount >= 0.0 && discount < 1.0))
    return fail(Str("garnet: gamma must be in [0, 1), got ", discount));
  return true;
}

FiniteMdp MakeGarnet(const GarnetConfig& config, uint64_t seed) {
  std::string error;
  if (!config.Validate(&error)) throw Error(error);
  const int n = config.num_states, num_actions = config.num_actions, b = config.branching;
  Rng rng(seed);
  FiniteMdp mdp;
  mdp.discount = config.discount;
  mdp.transitions.assign(static_cast<size_t>(num_actions), Mat::Zero(n, n));
  mdp.costs.resize(n, num_actions);
  std::vector<int> order(static_cast<size_t>(n));
  std::vector<double> cuts(static_cast<size_t>(b + 1));
  for (int s = 0; s < n; ++s) {
    for (int a = 0; a < num_actions; ++a) {
      // B distinct successors: the first B entries of a partial Fisher-Yates shuffle
      std::iota(order.begin(), order.end(), 0);
      for (int i = 0; i < b; ++i) {
        const int j = i + static_cast<int>(rng.UniformInt(static_cast<uint64_t>(n - i)));
        std::swap(order[i], order[j]);
      }
      // probabilities: gaps between sorted uniform cut points of [0, 1]
      cuts[0] = 0.0;
      cuts[b] = 1.0;
      for (int i = 1; i < b; ++i) cuts[i] = rng.Uniform();
      std::sort(cuts.begin() + 1, cuts.begin() + b);
      for (int i = 0; i < b; ++i) mdp.transitions[a](s, order[i]) = cuts[i + 1] - cuts[i];
      mdp.costs(s, a) = rng.Uniform();
    }
  }
  mdp.initial = Vec::Constant(n, 1.0 / n);
  RequireValid(mdp);
  return mdp;
}

OracleNoise ParseOracleNoise(const std::string& name) {
  if (name == "uniform") return OracleNoise::kUniform;
  if (name == "sign") return OracleNoise::kSign;
  if (name == "adversarial") return OracleNoise::kAdversarial;
  throw Error(Str("noise must be one of uniform|sign|adversarial, got '", name, "'"));
}

const char* OracleNoiseName(OracleNoise noise) {
  switch (noise) {
    case OracleNoise::kUniform:
      return "uniform";
    case OracleNoise::kSign:
      return "sign";
    case OracleNoise::kAdversarial:
      return "adversarial";
  }
  THOR_CHECK_MSG(false, "unknown OracleNoise " << static_cast<int>(noise));
}

Vec NoisyOracle(const Vec& optimal_values, double eps, OracleNoise noise, Rng* rng) {
  Require(eps >= 0.0 && std::isfinite(eps), Str("oracle error eps must be finite and >= 0, got ", eps));
  const Index n = optimal_values.size();
  Vec oracle = optimal_values;
  const double mean = n > 0 ? optimal_values.mean() : 0.0;
  for (Index s = 0; s < n; ++s) {
    double unit = 0.0;
    switch (noise) {
      case OracleNoise::kUniform:
        unit = rng->Uniform(-1.0, 1.0);
        break;
      case OracleNoise::kSign:
        unit = rng->Uniform() < 0.5 ? -1.0 : 1.0;
        break;
      case OracleNoise::kAdversarial:
        unit = optimal_values(s) <= mean ? 1.0 : -1.0;
        break;
    }
    oracle(s) += eps * unit;
  }
  return oracle;
}

}  // namespace thor::tabular
