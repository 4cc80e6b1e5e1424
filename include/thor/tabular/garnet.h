// Random finite MDPs of the Garnet family (Archibald, McKinnon and Thomas 1995; Bhatnagar et al.
// 2009) and imperfect oracles V^e = V* + eps * noise, for the k-sweep of Theorem 2.
//
// Garnet(S, A, B): for every (s, a), B distinct next states drawn uniformly without replacement;
// their probabilities are the gaps between B - 1 sorted uniform cut points of [0, 1] (a uniform
// point of the simplex); mean costs c(s, a) ~ U[0, 1); initial distribution uniform. Everything
// comes from one seeded thor::Rng, so (config, seed) determines the MDP on every platform.
//
// Oracle noise (each |V^e(s) - V*(s)| <= eps):
//   kUniform      noise(s) ~ U[-1, 1)
//   kSign         noise(s) = +-1 with probability 1/2 each
//   kAdversarial  noise(s) = +1 if V*(s) <= mean(V*), else -1: good states look worse and bad
//                 states look better, flattening V* as Theorem 1's oracle does (deterministic).
#ifndef THOR_TABULAR_GARNET_H_
#define THOR_TABULAR_GARNET_H_

#include <cstdint>
#include <string>

#include "thor/core/rng.h"
#include "thor/core/types.h"
#include "thor/tabular/finite_mdp.h"

namespace thor::tabular {

struct GarnetConfig {
  int num_states = 8;     // S >= 1
  int num_actions = 2;    // A >= 1
  int branching = 2;      // B in [1, S]: successors per (s, a)
  double discount = 0.9;  // gamma in [0, 1)

  bool Validate(std::string* error) const;
};

// Draws a Garnet MDP; throws thor::Error if the config is invalid.
FiniteMdp MakeGarnet(const GarnetConfig& config, uint64_t seed);

enum class OracleNoise { kUniform, kSign, kAdversarial };

// "uniform" | "sign" | "adversarial" (thor::Error naming the choices otherwise).
OracleNoise ParseOracleNoise(const std::string& name);
const char* OracleNoiseName(OracleNoise noise);

// V^e = V* + eps * noise (see above); eps >= 0.
Vec NoisyOracle(const Vec& optimal_values, double eps, OracleNoise noise, Rng* rng);

}  // namespace thor::tabular

#endif  // THOR_TABULAR_GARNET_H_
