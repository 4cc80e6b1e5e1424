// Two sweeps of one experiment that differ in some settings (float32 against float64 networks, two
// critic settings, ...), compared configuration by configuration on the final reward and the area
// under the curve (whether float32 networks learn as float64 ones do is one use). A configuration's
// runs of the same seed are paired: they start from the seed's initial weights and first batch in both sweeps, so each
// comparison is a paired t-test over the seeds both sweeps finished, which is more sensitive than
// comparing two unpaired means. A figure makes a dozen such tests, so "differs" is decided after
// Holm's correction over all of them: the chance that any "differs" is a false alarm stays at alpha.
#ifndef THOR_REPORT_SWEEP_COMPARISON_H_
#define THOR_REPORT_SWEEP_COMPARISON_H_

#include <string>
#include <utility>
#include <vector>

#include "thor/core/json_config.h"
#include "thor/core/stats.h"
#include "thor/exp/sweep.h"
#include "thor/report/curves.h"

namespace thor::report {

struct SweepSide {
  std::string dir;  // the sweep directory (the one holding sweep.json)
  std::vector<exp::RunSpec> plan;
  std::vector<GroupSummary> groups;
  double median_wall_s = 0;  // over the finished runs (NaN without any)
};

// `dir` is a `thor reproduce` output (with a sweep/ inside) or a sweep directory.
SweepSide LoadSweepSide(const std::string& dir);

// A resolved run setting whose value differs between the sweeps (values as JSON text).
struct SettingDifference {
  std::string key;
  std::string a, b;
};

struct ComparisonRow {
  std::string label, legend;
  PairedTTest final_test, auc_test;  // A minus B over the paired seeds
  double a_final = 0, b_final = 0, a_auc = 0, b_auc = 0;  // means over the paired seeds
  double final_p_holm = 0, auc_p_holm = 0;
  bool differs = false;  // either adjusted p below alpha
};

struct SweepComparison {
  std::string a_dir, b_dir, env;
  int horizon = 0;
  std::vector<SettingDifference> differences;  // "oracle" when the oracles differ beyond their provenance
  std::vector<ComparisonRow> rows;             // configurations with >= 2 paired seeds, A's order
  double alpha = 0.05;
  int tests = 0, differing = 0;  // tests made, and those that differ after Holm
  double a_median_wall_s = 0, b_median_wall_s = 0;
  std::string verdict;  // one sentence with the numbers
};

// The resolved settings in which each pair's two runs (A, B) differ, each key once with its first
// differing values; the oracles by their files' contents (their paths differ in every output
// directory), "oracle" when they compute different values.
std::vector<SettingDifference> DifferingSettings(
    const std::vector<std::pair<const exp::RunSpec*, const exp::RunSpec*>>& pairs);

// Throws when the sweeps are of different tasks or horizons, or share no configuration with two or
// more seeds finished in both.
SweepComparison CompareSweeps(const SweepSide& a, const SweepSide& b, double alpha = 0.05);

std::string SweepComparisonMarkdown(const SweepComparison& comparison);
Json SweepComparisonToJson(const SweepComparison& comparison);
// Writes the comparison to <stem>.md and <stem>.json, the stem being `out` without a trailing ".md";
// returns the stem.
std::string WriteSweepComparison(const SweepComparison& comparison, const std::string& out);

}  // namespace thor::report

#endif  // THOR_REPORT_SWEEP_COMPARISON_H_
