// Finite MDPs written as JSON, for `thor theory solve`:
//   {"discount": 0.9,
//    "costs": [[c(0,0), c(0,1), ...], ...],                        S rows of A mean costs
//    "transitions": [[[P(0|0,a0), P(1|0,a0), ...], ...], ...],     A matrices of S rows of S
//    "initial": [v(0), ...],                                       optional, uniform by default
//    "oracle": [Ve(0), ...]}                                       optional, V^e (default 0)
// Errors name the file, the key and the offending entry (a row not summing to 1, a wrong size).
#ifndef THOR_TABULAR_MDP_JSON_H_
#define THOR_TABULAR_MDP_JSON_H_

#include <string>

#include "thor/core/json_config.h"
#include "thor/tabular/finite_mdp.h"

namespace thor::tabular {

struct MdpWithOracle {
  FiniteMdp mdp;
  Vec oracle;  // zeros when the file has none
};

// Parses and validates; `where` names the source in messages. Throws thor::Error.
MdpWithOracle MdpFromJson(const Json& json, const std::string& where);
MdpWithOracle ReadMdpFile(const std::string& path);

}  // namespace thor::tabular

#endif  // THOR_TABULAR_MDP_JSON_H_
