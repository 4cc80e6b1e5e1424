// Where a sweep stands, from its directory alone (nothing is run): for a sweep that spans sessions or
// machines, per configuration the seeds finished, those with an interrupted run to resume (and how far
// it got) and those not started; the commits and vector instructions the finished runs were made with
// (runs of one commit on other vector instructions are other samples, not the same numbers), and the
// oracles they were shaped with; and the
// median wall time of a finished run, from which the time left is estimated.
#ifndef THOR_REPORT_SWEEP_STATUS_H_
#define THOR_REPORT_SWEEP_STATUS_H_

#include <map>
#include <string>
#include <vector>

#include "thor/core/json_config.h"

namespace thor::report {

struct PartialRun {
  int seed = 0;
  int iterations_done = 0;  // rows of its progress.csv
};

struct ConfigurationStatus {
  std::string label;            // "thor_k10"
  std::string legend;           // "THOR k=10"
  int iterations = 0;           // of each run
  std::vector<int> finished;    // seeds whose summary.json says complete or diverged
  std::vector<int> diverged;    // those of them that diverged
  std::vector<PartialRun> partial;  // interrupted runs with a state.json to resume from
  std::vector<int> missing;     // planned seeds with neither
  int planned() const { return int(finished.size() + partial.size() + missing.size()); }
};

struct SweepStatus {
  std::string sweep_dir;
  std::vector<ConfigurationStatus> configurations;  // in the plan's order
  std::map<std::string, int> commits;      // finished runs by commit (12 hex digits)
  std::map<std::string, int> vector_isas;  // finished runs by vector ISA ("unrecorded" before it was)
  // finished runs by the checksum of the oracle file that shaped them ("none": no oracle, as TRPO-GAE;
  // "unrecorded": shaped by an oracle, from before config.json recorded it)
  std::map<std::string, int> oracles;
  double median_wall_s = 0;  // of a finished run (NaN when none records it)
  // of the finished runs that record their wall time: the sum, and the sum of each run's wall time
  // times its worker threads (num_threads), its core-seconds
  double total_wall_s = 0, core_s = 0;
  int planned = 0, finished = 0;
  // wall seconds of one run at a time still needed: every unfinished run at the median, the partial
  // ones for their remaining iterations only (NaN without a median)
  double remaining_run_s = 0;
};

// `dir` is a sweep directory or a `thor reproduce` output; throws thor::Error naming it otherwise.
SweepStatus ReadSweepStatus(const std::string& dir);
// Seeds as ranges: {0, 1, 2, 5, 7, 8} -> "0-2, 5, 7-8".
std::string SeedRanges(std::vector<int> seeds);
// {"a": 3, "b": 1} -> "a (3), b (1)"; "none" when empty.
std::string RunCounts(const std::map<std::string, int>& counts);
std::string SweepStatusText(const SweepStatus& s);
Json SweepStatusToJson(const SweepStatus& s);

}  // namespace thor::report

#endif  // THOR_REPORT_SWEEP_STATUS_H_
