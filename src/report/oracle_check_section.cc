#include "thor/report/oracle_check_section.h"

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/json_config.h"
#include "thor/core/memory.h"
#include "thor/core/progress.h"
#include "thor/core/run_dir.h"
#include "thor/exp/sweep.h"
#include "thor/exp/sweep_oracle_check.h"
#include "thor/tabular/k_step.h"

namespace thor::report {
namespace {

std::string DescribeRun(const Json& identity) {
  return Str("commit ", identity.value("commit", "").substr(0, 12), " finished ", identity.value("finished_at", ""));
}

std::string Bins(const Json& row, const char* key, int digits) {
  std::string out;
  for (const Json& b : row.at("bins")) {
    if (!out.empty()) out += " / ";
    out += b.at("states").get<int>() > 0 ? FormatFixed(b.at(key).get<double>(), digits) : "–";
  }
  return out;
}

// Which learners the check's rows are. The check takes each configuration's first seed that had finished with
// its policy.bin on the machine it ran on, which need not be the sweep's first seed when the runs were spread
// over machines, so the sentence names the exceptions rather than claiming seed 0 for every row.
std::string LearnersSentence(const std::vector<exp::RunSpec>& plan, const Json& rows) {
  std::vector<std::string> labels;  // in the plan's order
  std::map<std::string, int> first_seed;
  std::map<std::string, std::string> legend;
  for (const exp::RunSpec& run : plan) {
    const auto [it, added] = first_seed.emplace(run.label, run.seed);
    if (added) {
      labels.push_back(run.label);
      legend[run.label] = run.legend;
    }
    it->second = std::min(it->second, run.seed);
  }
  std::map<std::string, int> checked;
  for (const Json& r : rows)
    if (r.contains("seed")) checked[r.at("source").get<std::string>()] = r["seed"].get<int>();
  std::string later, missing;
  for (const std::string& label : labels) {
    const auto c = checked.find(label);
    if (c == checked.end())
      missing += Str(missing.empty() ? "" : ", ", legend[label]);
    else if (c->second != first_seed[label])
      later += Str(later.empty() ? "" : ", ", legend[label], " (seed ", c->second, ")");
  }
  if (later.empty() && missing.empty()) return "Learners: the final policy of each configuration's first seed.";
  std::string out = "Learners: the final policy of each configuration's first seed that had finished, with its "
                    "policy, on the machine that ran the check";
  if (!later.empty()) out += Str("; a later seed than the sweep's first for ", later);
  if (!missing.empty()) out += Str("; none for ", missing, ", which the table leaves out");
  return out + ".";
}

// " ± SE" from a check's statistics, "" for the files written before the key.
std::string WithSe(const Json& stats, const char* key) {
  return stats.contains(key) ? Str(" ± ", FormatShort(stats.at(key).get<double>(), 2)) : "";
}

// Theorem 2's bound with the largest error on the learners' states. The theorem's eps bounds the
// oracle's error against V* uniformly; the check measures it against the expert's value V^e on sampled
// states, so the sentence names what it puts in for eps.
std::string TheoremBoundSentence(const Json& random_row, const Json* worst) {
  std::vector<int> ks;
  for (const Json& b : random_row.at("theorem2_bound")) ks.push_back(b.at("k").get<int>());
  if (worst == nullptr || ks.empty()) return "";
  const Json& o = worst->at("overall");
  const double eps = o.at("max_abs_error").get<double>(), discount = worst->at("discount").get<double>();
  std::string md = Str("\nTheorem 2's bound 2 gamma^k eps / (1 - gamma^k), with eps = ", FormatShort(eps, 4),
                       WithSe(o, "max_abs_error_se"), " (bootstrap SE), the largest abs error on the learners' states (",
                       worst->at("legend").get<std::string>(), " seed ", worst->at("seed").get<int>(), ")");
  if (o.contains("max_abs_error_beyond_noise"))
    md += Str("; ", FormatShort(o.at("max_abs_error_beyond_noise").get<double>(), 4),
              " of it lies beyond 2 SE of its state's Monte-Carlo value");
  md += ". This eps is the oracle's error against the expert's value V^e, not against V*: a proxy for the "
        "theorem's uniform eps, measured where the learners went. ";
  std::string bounds;
  for (int k : ks)
    bounds += Str(bounds.empty() ? "" : ", ", "k = ", k, ": ", FormatShort(tabular::StationaryBound(discount, k, eps), 3));
  return md + bounds + ".\n";
}

// The check's wall time and peak memory as a sentence, from the cost file beside oracle_check.json (""
// when there is none: the checks written before it, or a check that did not run here).
std::string CostSentence(const std::string& sweep_dir) {
  const std::string path = Str(sweep_dir, "/", exp::kOracleCheckCostFile);
  if (!FileExists(path)) return "";
  const Json cost = ReadJsonFile(path);
  const Json& peak = cost.at("peak_resident_bytes");
  return Str("\nThe check took ", FormatDuration(cost.at("wall_s").get<double>()), " of wall time for ",
             cost.at("policies").get<int>(), " policies (", cost.at("env_copies").get<int>(), " env copies at a time, ",
             cost.at("expert_env_steps").get<long long>(), " expert steps in all), and the process's resident set peaked at ",
             peak.is_number() ? FormatBytes(peak.get<double>()) : std::string("an unknown size"), " during it (binary ",
             cost.value("commit", "unknown").substr(0, 12), ").\n");
}

}  // namespace

std::string OracleCheckSection(const std::string& sweep_dir) {
  const std::string path = sweep_dir + "/oracle_check.json";
  if (!FileExists(path)) return "";
  const Json check = ReadJsonFile(path);
  try {
    const Json& rows = check.at("rows");
    if (rows.empty()) return "";
    const Json& first = rows[0];
    const std::vector<exp::RunSpec> plan = exp::ReadPlan(sweep_dir);
    std::string bins;
    for (const Json& b : first.at("bins"))
      bins += Str(bins.empty() ? "" : ", ", "[", b.at("t_begin").get<int>(), ", ", b.at("t_end").get<int>(), ")");
    std::string md = Str(
        "\n## Oracle error where the learner goes\n\n"
        "Theorem 2's epsilon is the oracle's error on the states the learner visits. `thor oracle check` drew ",
        check.at("options").at("states").get<int>(), " states (with their step t) from each policy's rollouts, "
        "restored each in the simulator and estimated the expert's true value there from ",
        check.at("options").at("rollouts").get<int>(), " rollouts of the expert to H. Error = oracle - expert; "
        "the oracle is ", first.at("oracle_form").get<std::string>(),
        check.at("options").value("oracle_clip", false) ? ", clipped to the task's return range as the runs use it"
                                                       : "",
        ". ", LearnersSentence(plan, rows), " Step bins: ", bins, ".\n\n"
        "| states from | seed | episode return | mean abs error (± SE) | max abs error (± bootstrap SE) | bias | "
        "mean SE | mean abs error by t-bin | bias by t-bin |\n|---|---|---|---|---|---|---|---|---|\n");
    // the largest error on any learner's states, which Theorem 2's bound takes (the random policy's
    // states are not where a learner goes)
    const Json* worst = nullptr;
    for (const Json& r : rows)
      if (r.contains("seed") && (worst == nullptr || r.at("overall").at("max_abs_error").get<double>() >
                                                         worst->at("overall").at("max_abs_error").get<double>()))
        worst = &r;
    // each learner's row against the run of its configuration and seed in the sweep now
    std::map<std::pair<std::string, int>, std::string> run_dirs;
    for (const exp::RunSpec& run : plan) run_dirs[{run.label, run.seed}] = run.dir;
    std::string earlier, unrecorded;
    for (const Json& r : rows) {
      const Json& o = r.at("overall");
      std::string seed = r.contains("seed") ? Str(r["seed"].get<int>()) : "–";
      if (r.contains("seed")) {
        const auto dir = run_dirs.find({r.at("source").get<std::string>(), r["seed"].get<int>()});
        const bool finished = dir != run_dirs.end() && RunDir::IsFinished(dir->second);
        const Json now = finished ? exp::RunIdentity(dir->second) : Json();
        const std::string name = Str(r.at("legend").get<std::string>(), " seed ", seed);
        if (!r.contains("run")) {
          seed += " †";
          unrecorded += Str(unrecorded.empty() ? "" : ", ", name);
        } else if (now != r["run"]) {
          seed += " *";
          earlier += Str(earlier.empty() ? "" : "; ", name, ": checked on the run of ", DescribeRun(r["run"]),
                         finished ? Str(", the sweep's is ", DescribeRun(now)) : ", which the sweep no longer holds finished");
        }
      }
      md += Str("| ", r.at("legend").get<std::string>(), " | ", seed,
                " | ", FormatFixed(r.at("episode_return_mean").get<double>(), 2), " | ",
                FormatShort(o.at("mean_abs_error").get<double>(), 3), WithSe(o, "mean_abs_error_se"), " | ",
                FormatShort(o.at("max_abs_error").get<double>(), 3), WithSe(o, "max_abs_error_se"), " | ",
                FormatShort(o.at("bias").get<double>(), 3), " | ", FormatShort(o.at("mean_se").get<double>(), 2),
                " | ", Bins(r, "mean_abs_error", 3), " | ", Bins(r, "bias", 3), " |\n");
    }
    md += TheoremBoundSentence(first, worst);
    md += CostSentence(sweep_dir);
    if (!earlier.empty())
      md += Str("\nRows marked * were checked on an earlier run of that configuration and seed than the sweep's (",
                earlier, "). The check runs again only where the expert's policy.bin is.\n");
    if (!unrecorded.empty())
      md += Str("\nRows marked † do not record which run they checked (the check predates that record): ", unrecorded,
                ". It may be an earlier run of that seed than the sweep's.\n");
    return md;
  } catch (const nlohmann::json::exception& e) {
    throw Error(Str(path, ": malformed oracle check: ", e.what()));
  }
}

}  // namespace thor::report
