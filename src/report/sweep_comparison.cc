#include "thor/report/sweep_comparison.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/run_dir.h"

namespace thor::report {
namespace {

const exp::RunSpec* FindRun(const std::vector<exp::RunSpec>& plan, const std::string& label, int seed) {
  for (const exp::RunSpec& r : plan)
    if (r.label == label && r.seed == seed) return &r;
  return nullptr;
}

// What an oracle file computes: its JSON without the provenance (`meta`: the command, commit and
// paths that made it) and the checksum over it, so that an oracle made again elsewhere from the same
// expert compares equal; a file that is missing or not a JSON object is its bytes ("" if missing).
std::string OracleContent(const std::string& path) {
  if (!FileExists(path)) return "";
  const std::string text = ReadFile(path);
  Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return text;
  j.erase("meta");
  j.erase("checksum");
  return j.dump();
}

std::string Number(double v, int digits) { return std::isfinite(v) ? FormatFixed(v, digits) : std::string("–"); }

std::string P(double p) {
  if (!std::isfinite(p)) return "–";
  return p < 0.001 ? std::string("< 0.001") : FormatFixed(p, 3);
}

std::string Interval(const PairedTTest& t) {
  return Str(Number(t.mean_difference, 2), " [", Number(t.ci_low, 2), ", ", Number(t.ci_high, 2), "]");
}

Json TestJson(const PairedTTest& t, double p_holm) {
  return {{"seeds", t.n},        {"mean_difference", NumberOrNull(t.mean_difference)},
          {"se", NumberOrNull(t.se)}, {"t", NumberOrNull(t.t)},
          {"p", NumberOrNull(t.p)},  {"p_holm", NumberOrNull(p_holm)},
          {"ci95", {NumberOrNull(t.ci_low), NumberOrNull(t.ci_high)}}};
}

}  // namespace

std::vector<SettingDifference> DifferingSettings(const std::vector<std::pair<const exp::RunSpec*, const exp::RunSpec*>>& pairs) {
  std::vector<SettingDifference> out;
  std::set<std::string> seen;
  bool oracle_compared = false;
  for (const auto& [ra, rb] : pairs) {
    const Json ja = ra->config.ToJson(), jb = rb->config.ToJson();
    for (const auto& [key, value] : ja.items()) {
      if (seen.contains(key)) continue;
      const Json other = jb.contains(key) ? jb[key] : Json(nullptr);
      if (value == other) continue;
      seen.insert(key);
      out.push_back({key, value.dump(), other.dump()});
    }
    if (!oracle_compared && !ra->oracle_file.empty() && !rb->oracle_file.empty()) {
      oracle_compared = true;
      if (OracleContent(ra->oracle_file) != OracleContent(rb->oracle_file))
        out.push_back({"oracle", Str("\"", ra->oracle_file, "\""), Str("\"", rb->oracle_file, "\"")});
    }
  }
  return out;
}

SweepSide LoadSweepSide(const std::string& dir) {
  SweepSide s;
  s.dir = exp::SweepDirOf(dir);
  s.plan = exp::ReadPlan(s.dir);
  s.groups = SummarizeSweep(s.dir);
  std::vector<double> walls;
  for (const exp::RunSpec& run : s.plan) {
    if (!RunDir::IsFinished(run.dir) || RunDir::IsDiverged(run.dir)) continue;
    const Json summary = ReadJsonFile(run.dir + "/summary.json");
    if (summary.contains("wall_s") && summary["wall_s"].is_number()) walls.push_back(summary["wall_s"].get<double>());
  }
  s.median_wall_s = Median(walls);
  return s;
}

SweepComparison CompareSweeps(const SweepSide& a, const SweepSide& b, double alpha) {
  if (!(alpha > 0 && alpha < 1)) throw Error(Str("alpha = ", alpha, " is outside (0, 1)"));
  if (a.plan.empty() || b.plan.empty())
    throw Error(Str("'", a.plan.empty() ? a.dir : b.dir, "' plans no runs"));
  const algos::PolicySearchConfig &ca = a.plan.front().config, &cb = b.plan.front().config;
  if (ca.env != cb.env || ca.horizon != cb.horizon)
    throw Error(Str("'", a.dir, "' (", ca.env, ", H = ", ca.horizon, ") and '", b.dir, "' (", cb.env,
                    ", H = ", cb.horizon, ") are not the same task"));
  SweepComparison c;
  c.a_dir = a.dir;
  c.b_dir = b.dir;
  c.env = ca.env;
  c.horizon = ca.horizon;
  c.alpha = alpha;
  c.a_median_wall_s = a.median_wall_s;
  c.b_median_wall_s = b.median_wall_s;

  std::vector<std::pair<const exp::RunSpec*, const exp::RunSpec*>> pairs;
  for (const GroupSummary& ga : a.groups) {
    const auto gb = std::find_if(b.groups.begin(), b.groups.end(),
                                 [&ga](const GroupSummary& g) { return g.label == ga.label; });
    if (gb == b.groups.end()) continue;
    std::vector<double> a_final, b_final, a_auc, b_auc;
    for (size_t i = 0; i < ga.seeds.size(); ++i) {
      const auto j = std::find(gb->seeds.begin(), gb->seeds.end(), ga.seeds[i]);
      if (j == gb->seeds.end()) continue;
      const size_t jb = static_cast<size_t>(j - gb->seeds.begin());
      a_final.push_back(ga.finals[i]);
      b_final.push_back(gb->finals[jb]);
      a_auc.push_back(ga.aucs[i]);
      b_auc.push_back(gb->aucs[jb]);
      const exp::RunSpec *ra = FindRun(a.plan, ga.label, ga.seeds[i]), *rb = FindRun(b.plan, ga.label, ga.seeds[i]);
      if (ra && rb) pairs.emplace_back(ra, rb);
    }
    if (a_final.size() < 2) continue;
    ComparisonRow row;
    row.label = ga.label;
    row.legend = ga.legend;
    row.final_test = PairedT(a_final, b_final);
    row.auc_test = PairedT(a_auc, b_auc);
    double unused;
    MeanStd(a_final, &row.a_final, &unused);
    MeanStd(b_final, &row.b_final, &unused);
    MeanStd(a_auc, &row.a_auc, &unused);
    MeanStd(b_auc, &row.b_auc, &unused);
    c.rows.push_back(std::move(row));
  }
  if (c.rows.empty())
    throw Error(Str("'", a.dir, "' and '", b.dir, "' share no configuration with 2 or more seeds finished in both"));
  c.differences = DifferingSettings(pairs);

  std::vector<double> p;
  for (const ComparisonRow& r : c.rows) {
    p.push_back(r.final_test.p);
    p.push_back(r.auc_test.p);
  }
  const std::vector<double> holm = HolmAdjusted(p);
  for (size_t i = 0; i < c.rows.size(); ++i) {
    ComparisonRow& r = c.rows[i];
    r.final_p_holm = holm[2 * i];
    r.auc_p_holm = holm[2 * i + 1];
    r.differs = r.final_p_holm < alpha || r.auc_p_holm < alpha;
  }
  for (size_t i = 0; i < p.size(); ++i) {
    if (std::isfinite(p[i])) ++c.tests;
    if (holm[i] < alpha) ++c.differing;
  }
  if (c.differing == 0) {
    c.verdict = Str("no configuration differs: all ", c.tests, " paired tests (final reward and area of ", c.rows.size(),
                    c.rows.size() == 1 ? " configuration" : " configurations", ") have a Holm-adjusted p of at least ", FormatShort(alpha, 3));
  } else {
    std::string which;
    for (const ComparisonRow& r : c.rows) {
      if (r.final_p_holm < alpha) which += Str(which.empty() ? "" : ", ", r.legend, " (final)");
      if (r.auc_p_holm < alpha) which += Str(which.empty() ? "" : ", ", r.legend, " (area)");
    }
    c.verdict = Str(c.differing, " of ", c.tests, " paired tests differ at a Holm-adjusted p below ",
                    FormatShort(alpha, 3), ": ", which);
  }
  return c;
}

std::string SweepComparisonMarkdown(const SweepComparison& c) {
  std::ostringstream md;
  md << "\n## Sweep comparison: A = `" << c.a_dir << "`, B = `" << c.b_dir << "`\n\n"
     << "Task `" << c.env << "`, H = " << c.horizon << ". ";
  if (c.differences.empty()) {
    md << "The paired runs' settings are the same (and so are their oracles).\n\n";
  } else {
    md << "Settings that differ (A / B):";
    for (const SettingDifference& d : c.differences) md << " `" << d.key << "` " << d.a << " / " << d.b << ";";
    md << "\n\n";
  }
  md << "Runs of one configuration and seed are paired; differences are A minus B over the seeds both "
        "finished, with their 95% confidence interval; p is a paired t-test's, and Holm's adjustment is over "
        "all "
     << c.tests << " tests.\n\n"
     << "| configuration | seeds | final A | final B | final A − B [95% CI] | p (Holm) | AUC A | AUC B | "
        "AUC A − B [95% CI] | p (Holm) |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ComparisonRow& r : c.rows)
    md << "| " << r.legend << " | " << r.final_test.n << " | " << Number(r.a_final, 2) << " | " << Number(r.b_final, 2)
       << " | " << Interval(r.final_test) << " | " << P(r.final_test.p) << " (" << P(r.final_p_holm) << ") | "
       << Number(r.a_auc, 2) << " | " << Number(r.b_auc, 2) << " | " << Interval(r.auc_test) << " | "
       << P(r.auc_test.p) << " (" << P(r.auc_p_holm) << ") |\n";
  md << "\nMedian wall time of a run: " << Number(c.a_median_wall_s, 1) << " s (A), " << Number(c.b_median_wall_s, 1)
     << " s (B)";
  if (std::isfinite(c.a_median_wall_s) && std::isfinite(c.b_median_wall_s) && c.b_median_wall_s > 0)
    md << ", A / B = " << FormatFixed(c.a_median_wall_s / c.b_median_wall_s, 2);
  md << ".\n\n**" << (c.differing == 0 ? "Same within seed noise" : "Differs") << "**: " << c.verdict << ".\n";
  return md.str();
}

Json SweepComparisonToJson(const SweepComparison& c) {
  Json differences = Json::array();
  for (const SettingDifference& d : c.differences) differences.push_back({{"key", d.key}, {"a", d.a}, {"b", d.b}});
  Json rows = Json::array();
  for (const ComparisonRow& r : c.rows)
    rows.push_back({{"configuration", r.legend},
                    {"label", r.label},
                    {"final", {r.a_final, r.b_final}},
                    {"auc", {r.a_auc, r.b_auc}},
                    {"final_test", TestJson(r.final_test, r.final_p_holm)},
                    {"auc_test", TestJson(r.auc_test, r.auc_p_holm)},
                    {"differs", r.differs}});
  return Json{{"a", c.a_dir},
              {"b", c.b_dir},
              {"env", c.env},
              {"horizon", c.horizon},
              {"differences", differences},
              {"rows", rows},
              {"alpha", c.alpha},
              {"tests", c.tests},
              {"differing", c.differing},
              {"median_wall_s", {NumberOrNull(c.a_median_wall_s), NumberOrNull(c.b_median_wall_s)}},
              {"same", c.differing == 0},
              {"verdict", c.verdict}};
}

std::string WriteSweepComparison(const SweepComparison& comparison, const std::string& out) {
  const std::string stem = out.ends_with(".md") ? out.substr(0, out.size() - 3) : out;
  WriteFileAtomic(stem + ".md", SweepComparisonMarkdown(comparison));
  WriteFileAtomic(stem + ".json", SweepComparisonToJson(comparison).dump(2) + "\n");
  return stem;
}

}  // namespace thor::report
