// An oracle V^e held for Python: a network oracle read from a file or fitted from demonstrations.
#ifndef THOR_PYTHON_ORACLE_HANDLE_H_
#define THOR_PYTHON_ORACLE_HANDLE_H_

#include <string>

#include "thor/algos/mlp_oracle.h"
#include "thor/core/json_config.h"

namespace thor::python {

struct OracleHandle {
  algos::MlpOracle mlp;
  std::string env_id;
  double discount = 0.0;
  Json meta = Json::object();

  const algos::CostToGoOracle& oracle() const { return mlp; }
};

}  // namespace thor::python

#endif  // THOR_PYTHON_ORACLE_HANDLE_H_
