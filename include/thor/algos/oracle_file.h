// The oracle file: what `thor oracle` writes and LoadOracle (thor/algos/oracle.h) reads, holding the
// task, the horizon and discount, the input standardisation, the target scale, the network, the fit
// report (`meta`), and a checksum of everything else:
//   {"format": "thor-oracle", "format_version": 2, "env_id": ..., "horizon": H, "obs_dim": d,
//    "discount": gamma, "input_mean": [d + 1], "input_std": [d + 1], "target_mean": .., "target_scale": ..,
//    "time_input": bool (version 2; version 1 files have none and use t),
//    "network": {"sizes", "activation", "params"}, "meta": {...}, "checksum": "<16 hex digits>"}
// The checksum is FNV-1a 64 of the compact dump of the object without "checksum" (nlohmann's dump
// is canonical: sorted keys, shortest round-trip doubles), so an edited or damaged file is refused.
#ifndef THOR_ALGOS_ORACLE_FILE_H_
#define THOR_ALGOS_ORACLE_FILE_H_

#include <string>

#include "thor/algos/mlp_oracle.h"
#include "thor/algos/run_oracle.h"
#include "thor/core/json_config.h"

namespace thor::algos {

// Writes `oracle` atomically to `path`. `meta` (e.g. the fit report and the demonstrations' path) is
// stored as given; `env_id` and `discount` are checked by readers that care.
void SaveOracle(const std::string& path, const MlpOracle& oracle, const std::string& env_id,
                double discount, const Json& meta);

// Reads an oracle file with its header; throws thor::Error naming the path and the problem.
struct OracleFile {
  MlpOracle oracle;
  std::string env_id;
  double discount = 0.0;
  Json meta;
  std::string checksum;  // the file's own (16 hex digits): which oracle it is, whatever its path

  // The task, discount and horizon it was fitted for (RequireOracleFits checks a run against them).
  OracleTask task() const { return {env_id, discount, oracle.horizon()}; }
};
// The one reader of oracle files: RunOracle::File, thor.load_oracle and the oracle check use it.
OracleFile ReadOracleFile(const std::string& path);

}  // namespace thor::algos

#endif  // THOR_ALGOS_ORACLE_FILE_H_
