// A sweep: every (configuration, seed) pair of an experiment as one `thor train --config FILE`
// process, J at a time. Each run's resolved config is written into its run directory
// (run_config.json) before the run starts, so a run directory holds the config it was started with.
// Resumable: a run whose directory holds a finished summary.json is kept and skipped; an interrupted
// run with a state.json resumes from it (thor train continues it exactly); any other run directory
// (crashed before its first state) is cleared and started again. The plan is written to
// <sweep_dir>/sweep.json so that plot and report know the configurations.
//
// Over MPI ranks (`mpirun -np N thor sweep`, options.comm of size N): rank 0 decides what to keep,
// resume and clear, writes the plan, and hands out the runs one at a time: each rank (rank 0 too)
// runs up to `jobs` of them as child processes and asks rank 0 for the next whenever one finishes.
// Rank 0 hands every run to one rank only, so no two ranks ever run the same run directory, even
// on different hosts sharing the sweep directory; resumability is the same as on one rank.
#ifndef THOR_EXP_SWEEP_H_
#define THOR_EXP_SWEEP_H_

#include <functional>
#include <string>
#include <vector>

#include "thor/algos/policy_search.h"
#include "thor/core/comm.h"
#include "thor/core/json_config.h"
#include "thor/core/messages.h"
#include "thor/exp/experiment_config.h"

namespace thor::exp {

struct RunSpec {
  std::string label;                // configuration, e.g. "thor_k10", "trpo"
  std::string legend;               // e.g. "THOR k=10", "TRPO-GAE"
  int seed = 0;
  std::string dir;                  // run directory: <sweep_dir>/runs/<RunName(config)>
  algos::PolicySearchConfig config; // resolved
  std::string oracle_file;          // the oracle's file beside it ("" for none); run_config.json
                                    // holds both (algos::RunConfigJson)
};

// The runs of `config` for seeds 0..seeds-1 under <sweep_dir>/runs/. `oracle_path` is given to every
// THOR run ("" is allowed only when the config has no k values).
std::vector<RunSpec> PlanSweep(const ExperimentConfig& config, const std::string& sweep_dir,
                               const std::string& oracle_path, int seeds);

// Writes <sweep_dir>/sweep.json: the config and the planned runs.
void WritePlan(const ExperimentConfig& config, const std::vector<RunSpec>& runs,
               const std::string& sweep_dir);
// Reads it back; throws thor::Error naming the file if it is missing or broken.
std::vector<RunSpec> ReadPlan(const std::string& sweep_dir, Json* config = nullptr);
// The sweep directory of `dir`: `dir` itself when it holds sweep.json, its sweep/ when it is a
// `thor reproduce` output; else throws thor::Error naming `dir`.
std::string SweepDirOf(const std::string& dir);

struct SweepOptions {
  int jobs = 1;               // processes at once (per rank over MPI ranks)
  std::string thor_binary;    // path of the `thor` executable ("" = this process's own)
  bool show_progress = false; // progress line on stderr, when it is a terminal
  Comm* comm = nullptr;       // the ranks to spread the runs over (null: this process alone)
};

// On rank 0 the whole sweep's counts; on the other ranks the runs they ran.
struct SweepOutcome {
  int skipped = 0;    // already finished
  int completed = 0;  // finished now
  int failed = 0;     // exited non-zero or was killed
  int elsewhere = 0;  // finished meanwhile by another process (a second sweep on the same directory)
  std::vector<std::string> failed_dirs;
};

SweepOutcome RunSweep(const std::vector<RunSpec>& runs, const SweepOptions& options);

// PlanSweep, WritePlan and RunSweep of `config` in `sweep_dir`, with a message before and after;
// throws thor::Error naming the failed runs' logs if any run failed (on rank 0, which alone writes
// the plan and speaks, over MPI ranks).
void ExecuteSweep(const ExperimentConfig& config, const std::string& sweep_dir, const std::string& oracle_path,
                  int seeds, const SweepOptions& options, const MessageSink& say);

// Runs `work` on rank 0 while the other ranks wait (sleeping, not spinning on a core), and returns
// its result on every rank; a thor::Error it throws is thrown on every rank.
std::string OnRankZero(Comm& comm, const std::function<std::string()>& work);

}  // namespace thor::exp

#endif  // THOR_EXP_SWEEP_H_
