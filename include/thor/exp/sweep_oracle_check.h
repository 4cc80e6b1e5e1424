// The oracle check of a figure (docs/method.md §11): the oracle's error against the expert's Monte-Carlo
// value on the states of a uniformly random policy and of each configuration's learner (the final
// policy of its first finished seed), so that a figure's report shows Theorem 2's epsilon where the
// learners went, beside the held-out accuracy on the expert's own states. It runs the expert in the
// simulator, so it is part of an experiment; report/oracle_check_section.h reads what it wrote.
#ifndef THOR_EXP_SWEEP_ORACLE_CHECK_H_
#define THOR_EXP_SWEEP_ORACLE_CHECK_H_

#include <string>

#include "thor/core/json_config.h"
#include "thor/core/messages.h"

namespace thor::exp {

struct SweepOracleCheckOptions {
  int states = 200;    // per policy
  int rollouts = 8;    // expert rollouts per state
  int episodes = 50;   // sampling episodes per policy
  uint64_t seed = 0;
  bool oracle_clip = false;  // the learners' oracle_clip (OracleCheckConfig)
  bool show_progress = false;  // a progress line on stderr over every policy's rollouts, when it is a terminal
};

// What the check cost, beside its results (<sweep_dir>/kOracleCheckCostFile): its wall time and the
// process's peak resident set during it, which change from one run of the check to the next while
// oracle_check.json does not.
inline constexpr char kOracleCheckCostFile[] = "oracle_check_cost.json";

// Checks `oracle_file` (whose expert run is `expert_dir`) on the random policy and on the learners of
// the sweep in `sweep_dir`; writes <sweep_dir>/oracle_check.json (the per-policy tables, no per-state
// values) and <sweep_dir>/oracle_check_cost.json (wall_s, peak_resident_bytes, policies, env_copies,
// expert_env_steps, commit). Returns false, writing nothing, when the expert's policy is not on this
// machine (a results directory from the repository holds no checkpoints): a committed check stays.
bool CheckOracleOnSweep(const std::string& sweep_dir, const std::string& oracle_file, const std::string& expert_dir,
                        const SweepOracleCheckOptions& options, const MessageSink& say);

// Which run a learner's row checked: its commit and the time it finished, from its summary.json. A
// sweep's run can be run again after the check (e.g. on another machine), and the check can be run
// again only where the expert's policy is, so a report compares this with the run there now.
Json RunIdentity(const std::string& run_dir);

}  // namespace thor::exp

#endif  // THOR_EXP_SWEEP_ORACLE_CHECK_H_
