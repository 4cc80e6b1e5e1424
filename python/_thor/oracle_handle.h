// An oracle V^e held for Python: a network oracle read from a file or fitted from demonstrations. It
// shapes a run as an oracle object (algos::RunOracle) that knows its task, so thor.train checks it
// against the run's as it checks a file.
#ifndef THOR_PYTHON_ORACLE_HANDLE_H_
#define THOR_PYTHON_ORACLE_HANDLE_H_

#include <string>

#include "thor/algos/mlp_oracle.h"
#include "thor/algos/run_oracle.h"
#include "thor/core/json_config.h"

namespace thor::python {

struct OracleHandle {
  algos::MlpOracle mlp;
  std::string env_id;
  double discount = 0.0;
  Json meta = Json::object();
  std::string label;     // where it came from: "thor.load_oracle('<path>')", "thor.fit_oracle on <task>"
  std::string checksum;  // the file's, when read from one

  const algos::CostToGoOracle& oracle() const { return mlp; }
  // The run's oracle: this object (which must outlive the run), its task and its file's checksum.
  algos::RunOracle AsRunOracle() const {
    return algos::RunOracle::Object(&mlp, label, algos::OracleTask{env_id, discount, mlp.horizon()}, checksum);
  }
};

}  // namespace thor::python

#endif  // THOR_PYTHON_ORACLE_HANDLE_H_
