// The cost of an experiment before it runs, so that a figure's core-hours are known before it starts: one
// policy-search iteration of a figure's task at its batch size, timed per phase, for THOR with an oracle and
// for TRPO-GAE, in each network precision and env-copy threading; the bare MuJoCo stepping under it; whether
// two one-thread runs side by side beat one run stepping its copies on two threads; and from that the
// core-hours of the figure at its seeds and iterations (expert included).
//
// Phases per iteration (PolicySearch's IterationStats, wall clock): env stepping (env_s), network
// passes (rollout_s - env_s: the policy's forward pass per step, the observation filter, sampling and
// the batch's bookkeeping), advantages (the oracle's V^e on every state, the old critic, eq. 1 and the
// truncated GAE), the critic's L-BFGS refit and the TRPO step. Each phase is scaled to exactly the
// config's batch (phase_s * batch / steps: whole episodes overshoot the batch), then the median over
// the repeats is taken per phase, and of the total separately (so the phases need not add up to the
// total's median).
//
// The oracle of a measurement is an untrained network of the oracle fit's shape (obs_dim + 1 inputs,
// OracleFitConfig::hidden tanh units, one output): V^e's cost does not depend on its weights, and k
// does not change the cost (the truncated GAE is one backward pass whatever k), so THOR at one k with
// an oracle stands for every THOR configuration of a figure, and TRPO-GAE for the baselines.
#ifndef THOR_EXP_ITERATION_COST_H_
#define THOR_EXP_ITERATION_COST_H_

#include <memory>
#include <string>
#include <vector>

#include "thor/algos/mlp_oracle.h"
#include "thor/algos/policy_search.h"
#include "thor/core/config_fields.h"
#include "thor/core/json_config.h"
#include "thor/core/messages.h"
#include "thor/exp/experiment_config.h"

namespace thor::exp {

// Seconds of one iteration, per phase, at the batch size.
struct PhaseCost {
  double env_s = 0;        // stepping the env copies
  double network_s = 0;    // the rest of the rollout: rollout_s - env_s
  double advantage_s = 0;  // oracle values, old critic, shaping, truncated GAE
  double critic_s = 0;     // critic refit
  double policy_s = 0;     // TRPO step
  double total_s = 0;      // the sum of the five
  double cpu_s = 0;        // CPU time over the iteration: the process's (every thread's), or for runs
                           // side by side, the run's own thread's
};

// The phases of one iteration scaled from its `stats.steps` steps to `batch` steps, each in wall time.
PhaseCost PhaseCostOf(const algos::IterationStats& stats, double cpu_s, int batch);
// The per-field median of `samples` (each field on its own); all NaN when empty.
PhaseCost MedianCost(const std::vector<PhaseCost>& samples);

// One setting of a measurement.
struct CostSetting {
  std::string figure;        // the experiment's name (fig2d)
  std::string label;         // "thor-k100" or "trpo"
  bool oracle = false;       // THOR with an (untrained) oracle of the fit's shape
  algos::PolicySearchConfig config;  // resolved: task, H, batch, k, precision, num_envs
  int num_threads = 1;               // the threads its iterations run on
};

// Settings for one experiment: THOR at k (with an oracle) in every precision of `precisions` and every
// (num_envs, num_threads) pair of `threading`, and TRPO-GAE in every precision at the first pair only
// (the oracle's cost is the difference of the two, and the threads step the same envs either way),
// from the experiment's run config of seed `seed`, with `sets` ("key=value") over every one. Throws
// thor::Error naming a bad key.
std::vector<CostSetting> CostSettings(const ExperimentConfig& experiment, int k,
                                      const std::vector<nn::Precision>& precisions,
                                      const std::vector<std::pair<int, int>>& threading,
                                      const ConfigOverrides<algos::PolicySearchConfig>& overrides,
                                      uint64_t seed = 0);

// An untrained V^e(s, t) network of the oracle fit's shape for observations of `obs_dim`.
std::unique_ptr<algos::MlpOracle> UntrainedOracle(int obs_dim, int horizon, uint64_t seed);

struct CostMeasurement {
  CostSetting setting;
  std::vector<PhaseCost> samples;  // the measured iterations, after the warm-up
  std::vector<double> steps;       // each measured iteration's steps (before scaling)
  PhaseCost median;
};

// Runs `warmup` iterations, then times `repeats` more (wall clock per phase; process CPU time).
CostMeasurement MeasureCost(const CostSetting& setting, int warmup, int repeats);

// Two runs of `setting` (seeds seed and seed + 1, as two runs of a sweep) in two threads at once,
// each stepping its copies in its own thread: each run's iterations after the warm-up are timed until
// both have `repeats`, so every timed iteration ran beside the other run. The measurement holds both
// runs' samples (its median is over both).
CostMeasurement MeasureSideBySide(const CostSetting& setting, int warmup, int repeats);

// The cost of every setting of one experiment, the bare stepping under it and the side-by-side
// throughput.
struct ExperimentCost {
  std::string figure, env;
  int horizon = 0, batch = 0;
  double bare_s_per_step = 0;         // CPU seconds of one bare MuJoCo env step (NaN: not MuJoCo)
  std::vector<CostMeasurement> settings;
  std::vector<CostMeasurement> side_by_side;  // one per precision measured (num_envs = 1 runs)
};

// "1x1,2x1,2x2" as (num_envs, num_threads) pairs: copies x threads, each >= 1, threads <= copies.
// Throws thor::Error naming the item that does not parse.
std::vector<std::pair<int, int>> ParseThreading(const std::string& text);

// What to measure.
struct CostOptions {
  int horizon_k = 100;       // THOR's k (any k costs the same)
  int warmup = 2;            // iterations before timing
  int repeats = 5;           // timed iterations per setting
  std::vector<nn::Precision> precisions{nn::Precision::kFloat64, nn::Precision::kFloat32};
  std::vector<std::pair<int, int>> threading{{1, 1}, {2, 2}};  // (num_envs, num_threads)
  bool side_by_side = true;  // also two one-copy runs at once, per precision
  long long bare_steps = 20000;  // bare MuJoCo steps timed (0: skip)
  ConfigOverrides<algos::PolicySearchConfig> overrides;  // over every run config
  MessageSink say;           // one line per setting measured
};

ExperimentCost MeasureExperimentCost(const ExperimentConfig& experiment, const CostOptions& options);

// The measurement named by (label, precision, num_envs, num_threads); null when it was not measured.
const CostMeasurement* FindCost(const ExperimentCost& cost, const std::string& label, nn::Precision precision,
                                int num_envs, int num_threads);

// Core-hours of a figure at `seeds` seeds: its THOR configurations (one per k value, each with the
// oracle) and baselines at the config's iterations and batch, plus the expert's iterations at its
// expert batch (costed as TRPO-GAE per step: the expert is a TRPO-GAE run on the task's physics).
struct PanelCoreHours {
  std::string figure;
  nn::Precision precision = nn::Precision::kFloat64;
  int seeds = 0, configurations = 0;
  double learner_steps = 0, expert_steps = 0;  // nominal: iterations x batch
  double learner_core_h = 0, expert_core_h = 0, total_core_h = 0;
  double bare_core_h = 0;        // the steps at the bare stepping rate (the floor)
  double multiple_of_bare = 0;   // total_core_h / bare_core_h
};
// From one-thread, one-copy measurements: `thor_s` and `trpo_s` seconds per env step of an iteration.
PanelCoreHours CorePanelHours(const ExperimentConfig& experiment, int seeds, nn::Precision precision,
                              double thor_s_per_step, double trpo_s_per_step, double bare_s_per_step);

// A whole report: every experiment measured, at `seeds` seeds.
struct CostReport {
  std::string commit, command_line, load;  // load: what else ran during the measurement
  int seeds = 25, warmup = 0, repeats = 0;
  std::vector<ExperimentCost> experiments;
  std::vector<ExperimentConfig> configs;  // same order
};

// The report as JSON (every sample, every run config and experiment config kept) and as Markdown
// tables (medians).
Json CostReportJson(const CostReport& report);
// A report read back from CostReportJson's JSON (the medians recomputed from the samples); throws
// thor::Error naming `where` and the key that is missing or wrong.
CostReport CostReportFromJson(const Json& j, const std::string& where);
// The experiments of several reports in one, in order (each report measured in its own window); an
// experiment measured in several reports (one precision each, say) becomes one with every setting,
// and the first bare stepping rate measured; the commits and loads are listed once each, the command
// lines all. The seeds, warm-up and repeats must agree, and the task,
// batch and H of an experiment. Throws thor::Error otherwise or for none.
CostReport MergeCostReports(const std::vector<CostReport>& reports);
std::string CostReportMarkdown(const CostReport& report);

}  // namespace thor::exp

#endif  // THOR_EXP_ITERATION_COST_H_
