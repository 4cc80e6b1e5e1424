// Which oracle form a figure uses, decided from two sweeps of the same task (docs/method.md §8.3): one
// with the time-input oracle V^e(s, t) of the authors' code, one with the stationary V^e(s) of the
// paper's analysis. The rule: the form whose THOR runs with k > 1 have the larger area under the
// curve, averaged over the k values both sweeps ran with two or more seeds, when that difference exceeds twice its standard
// error; within seed noise, the form with the smaller oracle error on the learners' states (the oracle
// check's Theorem 2 epsilon), else on the random policy's, decides; without checks, the larger area.
#ifndef THOR_REPORT_FORM_DECISION_H_
#define THOR_REPORT_FORM_DECISION_H_

#include <cmath>
#include <string>
#include <vector>

#include "thor/core/json_config.h"
#include "thor/report/curves.h"

namespace thor::report {

// One sweep as the decision reads it. NaN for a check that is absent.
struct FormSweep {
  std::string dir;          // the `thor reproduce` output directory
  bool time_input = false;  // the oracle's form
  std::string env;
  int horizon = 0;
  std::vector<GroupSummary> groups;
  double random_mean_abs_error = std::nan("");  // oracle check on the uniformly random policy
  double random_bias = std::nan("");
  double learner_mean_abs_error = std::nan("");  // mean over the checked THOR learners with k > 1
  int learners_checked = 0;
};

// Reads <dir>/oracle/oracle.json (form, task, horizon), <dir>/sweep (the runs) and, when present,
// <dir>/sweep/oracle_check.json. Errors name the directory and the missing file.
FormSweep LoadFormSweep(const std::string& dir);

// One configuration of both sweeps; `time` and `stationary` are copies of their groups.
struct FormRow {
  std::string legend;
  bool thor = false;
  int k = 0;
  GroupSummary time, stationary;
  double auc_difference = 0, auc_se = 0;  // time-input minus stationary, Welch's SE
  double final_difference = 0, final_se = 0;
  ShapedRewardMeans time_shaped{}, stationary_shaped{};
};

struct FormDecision {
  std::string env;
  int horizon = 0;
  std::string time_dir, stationary_dir;
  std::vector<FormRow> rows;  // every configuration both sweeps ran with finished runs, time sweep's order
  int compared = 0;           // THOR configurations with k > 1 among them, with >= 2 runs in each
  double mean_auc_difference = 0, mean_auc_se = 0;  // over those, time-input minus stationary
  int time_larger = 0, stationary_larger = 0;       // of those, by area
  bool significant = false;                         // |mean difference| > 2 SE
  double time_learner_error = std::nan(""), stationary_learner_error = std::nan("");
  double time_random_error = std::nan(""), stationary_random_error = std::nan("");
  bool chosen_time_input = false;
  std::string reason;  // one sentence with the numbers that decided it
};

// Decides between the two sweeps, given in either order. Throws when they are of different tasks or
// horizons, of the same form, or share no THOR configuration with k > 1 that has two or more
// finished runs in each.
FormDecision DecideOracleForm(const FormSweep& a, const FormSweep& b);

// The decision as a Markdown section (the table that decided it) and as JSON.
std::string FormDecisionMarkdown(const FormDecision& decision);
Json FormDecisionToJson(const FormDecision& decision);

// Decides between the sweeps of the `thor reproduce` outputs `dir_a` and `dir_b` (either order) and
// records the decision where the reports show it: oracle_form.md and oracle_form.json into both
// sweeps, whose report.md is written again (WriteReport), and the JSON also to `json_path` unless it
// is empty. Throws as DecideOracleForm does.
FormDecision RecordOracleFormDecision(const std::string& dir_a, const std::string& dir_b,
                                      const std::string& json_path = "");

}  // namespace thor::report

#endif  // THOR_REPORT_FORM_DECISION_H_
