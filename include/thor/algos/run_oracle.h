// The oracle a run is shaped by, as one value resolved once and passed beside the config (the config
// holds the learner's settings; the oracle is an input, like the env factory):
//   none      V^e = 0 (TRPO-GAE for k >= H)
//   a file    written by `thor oracle`, read and checksum-verified once; it carries the task, discount
//             and horizon it was fitted for, and its checksum names it whatever its path
//   an object an oracle the caller holds (a C++ CostToGoOracle, a Python thor.Oracle), with a label
//             for the record and, when known, the task it was fitted for
// The run checks a known task against its own (RequireOracleFits) for every env, registered or not:
// a user's env (C++ or Python) is the task its id names (EnvSpec::id: a Python env's spec.id, else its
// class name), the id its demonstrations record and a fitted oracle carries.
#ifndef THOR_ALGOS_RUN_ORACLE_H_
#define THOR_ALGOS_RUN_ORACLE_H_

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "thor/algos/oracle.h"
#include "thor/core/json_config.h"

namespace thor::algos {

// What an oracle was fitted for: V^e is the expert's reward-to-go on this task, discount and horizon.
struct OracleTask {
  std::string env_id;     // the task (its dense twin, or the sparse task of a dense one, also fits)
  double discount = 0.0;  // gamma of the reward-to-go
  int horizon = 0;        // H
};

// Refuses an oracle fitted for `fitted` on a run on task `env_id` with `discount` and horizon H,
// naming `what` (e.g. "oracle 'o.json'") and both values. Registered tasks that share their states
// (a sparse task and its dense twin) fit each other.
void RequireOracleFits(const OracleTask& fitted, const std::string& what, const std::string& env_id,
                       double discount, int horizon);

class RunOracle {
 public:
  // None: V^e = 0 (from nullptr too, as a null oracle pointer says).
  RunOracle() = default;
  RunOracle(std::nullptr_t) {}  // NOLINT(google-explicit-constructor)
  // The oracle file at `path`, read and verified (thor/algos/oracle_file.h); throws thor::Error naming
  // the path and the problem.
  static RunOracle File(const std::string& path);
  // An oracle the caller holds, which must outlive every run it shapes; `label` names it in the
  // run's record (config.json's "oracle_object"); `task`, when given, is checked like a file's;
  // `checksum`, when known (a Python oracle read from a file), is recorded like a file's.
  static RunOracle Object(const CostToGoOracle* oracle, std::string label, std::optional<OracleTask> task = {},
                          std::string checksum = "");

  // V^e, or null for none.
  const CostToGoOracle* get() const { return oracle_; }
  bool has_value() const { return oracle_ != nullptr; }
  bool is_file() const { return !file_.empty(); }
  bool is_object() const { return has_value() && file_.empty(); }
  const std::string& file() const { return file_; }          // the file's path ("" unless a file)
  const std::string& checksum() const { return checksum_; }  // the file's own ("" when unknown)
  const std::string& label() const { return label_; }        // an object's label, a file's path
  const std::optional<OracleTask>& task() const { return task_; }
  // "oracle 'o.json'", "oracle object 'walk-right'", "no oracle": for messages.
  std::string Describe() const;
  // RequireOracleFits for a run on `env_id` with `discount` and H, when the task is known.
  void RequireFits(const std::string& env_id, double discount, int horizon) const;
  // {"file", "checksum", "env_id", "discount", "horizon"} or {"object", ...}; null for none.
  Json ToJson() const;

 private:
  std::shared_ptr<const CostToGoOracle> owned_;  // a file's network
  const CostToGoOracle* oracle_ = nullptr;
  std::string file_, checksum_, label_;
  std::optional<OracleTask> task_;
};

}  // namespace thor::algos

#endif  // THOR_ALGOS_RUN_ORACLE_H_
