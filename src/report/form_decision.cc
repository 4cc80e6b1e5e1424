#include "thor/report/form_decision.h"

#include <cmath>
#include <sstream>

#include "thor/algos/oracle_file.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/exp/oracle_discounts.h"
#include "thor/report/claims.h"
#include "thor/report/plot.h"

namespace thor::report {
namespace {

bool Truncating(const GroupSummary& g) { return g.thor && g.k > 1; }

// a configuration enters the decision only with a standard error on both sides
bool Decides(const GroupSummary& time, const GroupSummary& stationary) {
  return Truncating(time) && time.runs >= 2 && stationary.runs >= 2;
}

const GroupSummary* Matching(const std::vector<GroupSummary>& groups, const GroupSummary& like) {
  for (const GroupSummary& g : groups)
    if (g.thor == like.thor && (!g.thor || g.k == like.k) && g.runs > 0) return &g;
  return nullptr;
}

std::string Cell(double mean, double std) {
  return Str(FormatFixed(mean, 2), " ± ", std::isfinite(std) ? FormatFixed(std, 2) : std::string("–"));
}

std::string Short(double v) { return std::isfinite(v) ? FormatShort(v, 3) : std::string("–"); }

}  // namespace

FormSweep LoadFormSweep(const std::string& dir) {
  // the runs' oracle: oracle.json, or the one at their discount (exp/oracle_discounts.h)
  const std::string oracle_path = exp::OracleFileOfSweep(dir + "/oracle", dir + "/sweep");
  if (!FileExists(oracle_path))
    throw Error(Str("'", dir, "' is not a `thor reproduce` output of THOR with an oracle: no ", oracle_path));
  if (!FileExists(dir + "/sweep/sweep.json"))
    throw Error(Str("'", dir, "' holds no sweep: no ", dir, "/sweep/sweep.json"));
  const algos::OracleFile oracle = algos::ReadOracleFile(oracle_path);
  FormSweep s;
  s.dir = dir;
  s.time_input = oracle.oracle.time_input();
  s.env = oracle.env_id;
  s.horizon = oracle.oracle.horizon();
  s.groups = SummarizeSweep(dir + "/sweep");
  const std::string check_path = dir + "/sweep/oracle_check.json";
  if (!FileExists(check_path)) return s;
  const Json check = ReadJsonFile(check_path);
  try {
    double learner_sum = 0;
    for (const Json& row : check.at("rows")) {
      const Json& overall = row.at("overall");
      const std::string source = row.at("source").get<std::string>();
      if (source == "random") {
        s.random_mean_abs_error = overall.at("mean_abs_error").get<double>();
        s.random_bias = overall.at("bias").get<double>();
        continue;
      }
      for (const GroupSummary& g : s.groups)
        if (g.label == source && Truncating(g)) {
          learner_sum += overall.at("mean_abs_error").get<double>();
          ++s.learners_checked;
        }
    }
    if (s.learners_checked > 0) s.learner_mean_abs_error = learner_sum / s.learners_checked;
  } catch (const nlohmann::json::exception& e) {
    throw Error(Str(check_path, ": malformed oracle check: ", e.what()));
  }
  return s;
}

FormDecision DecideOracleForm(const FormSweep& a, const FormSweep& b) {
  if (a.time_input == b.time_input)
    throw Error(Str("'", a.dir, "' and '", b.dir, "' both use the ", algos::OracleFormName(a.time_input),
                    " oracle: compare a time-input sweep with a stationary one"));
  if (a.env != b.env || a.horizon != b.horizon)
    throw Error(Str("'", a.dir, "' (", a.env, ", H = ", a.horizon, ") and '", b.dir, "' (", b.env, ", H = ",
                    b.horizon, ") are not the same task"));
  const FormSweep& time = a.time_input ? a : b;
  const FormSweep& stationary = a.time_input ? b : a;
  FormDecision d;
  d.env = time.env;
  d.horizon = time.horizon;
  d.time_dir = time.dir;
  d.stationary_dir = stationary.dir;
  double difference_sum = 0, variance_sum = 0;
  for (const GroupSummary& g : time.groups) {
    const GroupSummary* other = g.runs > 0 ? Matching(stationary.groups, g) : nullptr;
    if (other == nullptr) continue;
    FormRow row;
    row.legend = g.legend;
    row.thor = g.thor;
    row.k = g.k;
    row.time = g;
    row.stationary = *other;
    row.auc_difference = g.auc_mean - other->auc_mean;
    row.auc_se = DifferenceSe(g.auc_std, g.runs, other->auc_std, other->runs);
    row.final_difference = g.final_mean - other->final_mean;
    row.final_se = DifferenceSe(g.final_std, g.runs, other->final_std, other->runs);
    row.time_shaped = ShapedRewardOf(g);
    row.stationary_shaped = ShapedRewardOf(*other);
    if (Decides(g, *other)) {
      ++d.compared;
      difference_sum += row.auc_difference;
      variance_sum += row.auc_se * row.auc_se;
      if (row.auc_difference > 0) ++d.time_larger;
      if (row.auc_difference < 0) ++d.stationary_larger;
    }
    d.rows.push_back(std::move(row));
  }
  if (d.compared == 0)
    throw Error(Str("'", time.dir, "' and '", stationary.dir,
                    "' share no THOR configuration with k > 1 that has at least 2 finished runs in each"));
  // the configurations' runs are independent, so the variances of their differences add
  d.mean_auc_difference = difference_sum / d.compared;
  d.mean_auc_se = std::sqrt(variance_sum) / d.compared;
  d.significant = variance_sum > 0 && std::abs(d.mean_auc_difference) > 2 * d.mean_auc_se;
  d.time_learner_error = time.learner_mean_abs_error;
  d.stationary_learner_error = stationary.learner_mean_abs_error;
  d.time_random_error = time.random_mean_abs_error;
  d.stationary_random_error = stationary.random_mean_abs_error;

  const std::string auc = Str("the area under the curve of THOR with k > 1, averaged over ", d.compared,
                              " k values with 2 or more seeds in each sweep, differs by ", FormatFixed(d.mean_auc_difference, 2), " ± ",
                              FormatFixed(d.mean_auc_se, 2), " (time-input minus stationary, SE)");
  if (d.significant) {
    d.chosen_time_input = d.mean_auc_difference > 0;
    d.reason = Str(auc, ": significant, for the ", algos::OracleFormName(d.chosen_time_input), " form");
    return d;
  }
  const bool learners = std::isfinite(d.time_learner_error) && std::isfinite(d.stationary_learner_error);
  const bool random = std::isfinite(d.time_random_error) && std::isfinite(d.stationary_random_error);
  if (learners || random) {
    const double te = learners ? d.time_learner_error : d.time_random_error;
    const double se = learners ? d.stationary_learner_error : d.stationary_random_error;
    d.chosen_time_input = te < se;
    d.reason = Str(auc, ": within seed noise, so the oracle check decides: mean abs error on the ",
                   learners ? "learners'" : "random policy's", " states ", Short(te), " (time-input) against ",
                   Short(se), " (stationary)");
    return d;
  }
  d.chosen_time_input = d.mean_auc_difference > 0;
  d.reason = Str(auc, ": within seed noise and no oracle check to break the tie; the larger area decides");
  return d;
}

std::string FormDecisionMarkdown(const FormDecision& d) {
  std::ostringstream md;
  md << "\n## Oracle form: time-input V^e(s, t) against stationary V^e(s)\n\n"
     << "Task `" << d.env << "`, H = " << d.horizon << ". Time-input sweep: `" << d.time_dir
     << "`; stationary sweep: `" << d.stationary_dir << "`. Differences are time-input minus stationary, "
     << "with Welch's standard error.\n\n"
     << "| configuration | seeds (t / s) | AUC time-input | AUC stationary | AUC difference | "
        "final time-input | final stationary | final difference | shaped reward in the last k steps (t / s) |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const FormRow& r : d.rows) {
    const std::string shaped =
        r.thor ? Str(Short(r.time_shaped.last_k), " / ", Short(r.stationary_shaped.last_k)) : std::string("–");
    md << "| " << r.legend << " | " << r.time.runs << " / " << r.stationary.runs << " | "
       << Cell(r.time.auc_mean, r.time.auc_std) << " | " << Cell(r.stationary.auc_mean, r.stationary.auc_std)
       << " | " << Cell(r.auc_difference, r.auc_se) << " | " << Cell(r.time.final_mean, r.time.final_std) << " | "
       << Cell(r.stationary.final_mean, r.stationary.final_std) << " | " << Cell(r.final_difference, r.final_se)
       << " | " << shaped << " |\n";
  }
  md << "\nOracle check, mean abs error of V^e against the expert's Monte-Carlo value: on the random policy's "
     << "states " << Short(d.time_random_error) << " (time-input) and " << Short(d.stationary_random_error)
     << " (stationary); on the THOR k > 1 learners' states " << Short(d.time_learner_error) << " and "
     << Short(d.stationary_learner_error) << " (– where the sweep has no check).\n\n"
     << "Area larger with time-input for " << d.time_larger << " of " << d.compared
     << " THOR configurations with k > 1, with stationary for " << d.stationary_larger << ".\n\n"
     << "**Chosen: " << algos::OracleFormName(d.chosen_time_input) << "**: " << d.reason << ".\n";
  return md.str();
}

Json FormDecisionToJson(const FormDecision& d) {
  Json rows = Json::array();
  for (const FormRow& r : d.rows)
    rows.push_back({{"configuration", r.legend},
                    {"thor", r.thor},
                    {"k", r.k},
                    {"seeds", {r.time.runs, r.stationary.runs}},
                    {"auc", {r.time.auc_mean, r.stationary.auc_mean}},
                    {"auc_std", {r.time.auc_std, r.stationary.auc_std}},
                    {"auc_difference", r.auc_difference},
                    {"auc_se", r.auc_se},
                    {"final", {r.time.final_mean, r.stationary.final_mean}},
                    {"final_std", {r.time.final_std, r.stationary.final_std}},
                    {"final_difference", r.final_difference},
                    {"final_se", r.final_se}});
  return Json{{"env", d.env},
              {"horizon", d.horizon},
              {"time_input_dir", d.time_dir},
              {"stationary_dir", d.stationary_dir},
              {"rows", rows},
              {"compared", d.compared},
              {"mean_auc_difference", d.mean_auc_difference},
              {"mean_auc_se", d.mean_auc_se},
              {"significant", d.significant},
              {"time_input_larger", d.time_larger},
              {"stationary_larger", d.stationary_larger},
              {"learner_mean_abs_error", {NumberOrNull(d.time_learner_error), NumberOrNull(d.stationary_learner_error)}},
              {"random_mean_abs_error", {NumberOrNull(d.time_random_error), NumberOrNull(d.stationary_random_error)}},
              {"chosen", algos::OracleFormName(d.chosen_time_input)},
              {"reason", d.reason}};
}

FormDecision RecordOracleFormDecision(const std::string& dir_a, const std::string& dir_b,
                                      const std::string& json_path) {
  const FormDecision d = DecideOracleForm(LoadFormSweep(dir_a), LoadFormSweep(dir_b));
  const std::string md = FormDecisionMarkdown(d);
  const std::string json = FormDecisionToJson(d).dump(2) + "\n";
  // both sweeps' reports show the table that decided between them
  for (const std::string& dir : {d.time_dir, d.stationary_dir}) {
    WriteFileAtomic(dir + "/sweep/oracle_form.md", md);
    WriteFileAtomic(dir + "/sweep/oracle_form.json", json);
    WriteReport(dir + "/sweep");
  }
  if (!json_path.empty()) WriteFileAtomic(json_path, json);
  return d;
}

}  // namespace thor::report
