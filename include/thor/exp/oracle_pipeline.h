// The oracle pipeline of the paper (docs/method.md §9-10) as library functions, each writing a file the
// next one reads and reporting through a MessageSink (the library never prints): TrainExpert (TRPO-GAE, gamma 0.99, lambda 1.0) -> RecordDemos (stochastic expert,
// HDF5 in Minari's layout) -> FitOracleFile (TD schedule, td0 or mc; held-out accuracy). PrepareOracle
// chains them for an experiment, reusing every artifact whose stamp (the config it was made with)
// matches; RunExperiment then sweeps THOR's k values and the baselines over seeds.
#ifndef THOR_EXP_ORACLE_PIPELINE_H_
#define THOR_EXP_ORACLE_PIPELINE_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "thor/algos/oracle_fit.h"
#include "thor/algos/policy_search.h"
#include "thor/core/comm.h"
#include "thor/core/config_fields.h"
#include "thor/core/json_config.h"
#include "thor/core/messages.h"
#include "thor/data/minari.h"
#include "thor/envs/env.h"
#include "thor/exp/coverage_demos.h"
#include "thor/exp/experiment_config.h"
#include "thor/exp/oracle_discounts.h"
#include "thor/exp/plateau.h"
#include "thor/exp/sweep.h"

namespace thor::exp {

struct ExpertOptions {
  std::string env;
  int horizon = 0;
  std::string out;
  int iterations = 100;
  int batch = 5000;
  uint64_t seed = 0;
  double discount = kExpertDiscount;
  double gae_lambda = kExpertLambda;
  // the caller's settings over all of the above (`thor expert --set`)
  ConfigOverrides<algos::PolicySearchConfig> overrides;
  bool until_plateau = false;  // stop once the curve plateaus by `plateau` (`iterations` the cap)
  PlateauRule plateau;         // its ceiling: the task's largest return, when TrainExpert finds one
  bool overwrite = false;  // replace a finished run in `out` (RunOptions::overwrite)
};

struct DemosOptions {
  std::string expert;  // run dir with policy.bin
  int64_t steps = 25000;
  std::string out;
  uint64_t seed = 0;
  std::string env;     // task to record on; default the expert's
  int horizon = 0;     // 0: the task's default (or the expert's, when recording on its own task)
  bool deterministic = false;
  std::string minari_dataset_id;  // set: write the Minari dataset <out>/<id>/data/ (data/minari.h)
  CoverageConfig coverage;  // a share of the steps in episodes started where a perturbed expert goes
                            // (exp/coverage_demos.h); off by default
};

struct OracleOptions {
  std::string demos;
  std::string out;
  algos::OracleFitMethod method = algos::OracleFitMethod::kTdSchedule;
  double gamma = 0.995;
  uint64_t seed = 0;
  double holdout = 0.2;
  std::optional<bool> time_input;  // V^e(s, t) or V^e(s); unset: the task's form (algos::DefaultTimeInput)
  // the caller's fit settings over all of the above (`thor oracle --set`)
  ConfigOverrides<algos::OracleFitConfig> overrides;
};

// The policy-search config of an expert run (TRPO-GAE, the authors' expert settings).
algos::PolicySearchConfig ExpertConfig(const ExpertOptions& o);
// The expert's plateau rule with the ceiling of its task (the largest undiscounted return at its H).
PlateauRule ExpertPlateauRule(const ExpertOptions& o);
// The iterations an expert trains before the rule may stop it: 4 windows, so that the two windows the
// rule compares are whole ones of `rule.window` (a shorter curve's windows shrink to a quarter of it,
// which is for judging a finished curve, too noisy to stop on) and the curve's first half, where the
// learning is, stays out of them.
int ExpertMinIterations(const PlateauRule& rule);
// Trains the expert; with until_plateau it stops at the first iteration from ExpertMinIterations on
// where ExpertPlateauRule holds (its summary's "stopped_at") or at the cap, and says which.
algos::RunResult TrainExpert(const ExpertOptions& o, const std::string& command_line, const MessageSink& say);

Json DemosStamp(const DemosOptions& o);
// The Minari description of `env`'s spaces for the dataset `dataset_id` (float32 observations where
// Gymnasium's task has them; Gymnasium's MuJoCo actions are float32 Boxes).
data::MinariDatasetSpec MinariSpecForEnv(const envs::Env& env, const std::string& dataset_id);
void RecordDemos(const DemosOptions& o, const std::string& command_line, const MessageSink& say);

// The fit's settings: the defaults, the oracle form (o.time_input, else that of `env_id`), the options,
// then `o.overrides`.
algos::OracleFitConfig OracleConfig(const OracleOptions& o, const std::string& env_id);
algos::OracleFitResult FitOracleFile(const OracleOptions& o, const std::string& command_line,
                                     const MessageSink& say);

// A recorded stamp in today's form (e.g. with today's defaults for the keys an older binary did not
// write); throws if today's configs refuse it. Its arguments: the recorded stamp and its file.
using StampReader = std::function<Json(const Json&, const std::string&)>;

// Whether `stamp_path` holds `stamp`, exactly or once `today` has read it (false if it is missing,
// unreadable or refused).
bool StampMatches(const std::string& stamp_path, const Json& stamp, const StampReader& today = nullptr);
void WriteStamp(const std::string& stamp_path, const Json& stamp);

// Expert, demonstrations and oracle for `config` under `dir`; returns the oracle file of the THOR runs
// (the one at their discount, with oracle.discounts).
std::string PrepareOracle(const ExperimentConfig& config, const std::string& dir,
                          const std::string& command_line, const MessageSink& say);
// The same, returning every oracle the recipe fits: one per entry of oracle.discounts (each in its own
// file, exp/oracle_discounts.h), from one expert and one demonstrations file; without the list the one
// oracle.json at the runs' discount.
std::vector<DiscountOracle> PrepareOracles(const ExperimentConfig& config, const std::string& dir,
                                           const std::string& command_line, const MessageSink& say);

// The held-out and training accuracy recorded in an oracle file, as flat key/value pairs.
Json OracleAccuracySummary(const std::string& oracle_path);

struct ExperimentRunOptions {
  std::string dir;           // everything goes under it: oracle/, sweep/
  int seeds = 1;             // seeds per configuration, from the config's first_seed
  int jobs = 2;              // runs at once
  std::string command_line;  // recorded in the artifacts
  MessageSink say;           // one line per step of the pipeline and the sweep
  bool show_progress = false;  // the sweep's progress line on stderr, when it is a terminal
  Comm* comm = nullptr;        // MPI ranks: rank 0 prepares the oracle, then the sweep spreads over them
};

// PrepareOracle (when the config has k values; on rank 0 while the other ranks wait), then the
// resumable sweep (over the ranks of options.comm); returns the sweep dir.
// Throws thor::Error if any run failed.
std::string RunExperiment(const ExperimentConfig& config, const ExperimentRunOptions& options);

}  // namespace thor::exp

#endif  // THOR_EXP_ORACLE_PIPELINE_H_
