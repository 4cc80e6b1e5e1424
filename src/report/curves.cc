#include "thor/report/curves.h"

#include <cmath>
#include <initializer_list>

#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/logger.h"
#include "thor/core/run_dir.h"
#include "thor/core/stats.h"
#include "thor/exp/sweep.h"

namespace thor::report {
namespace {

// The first of `names` that `table` has a column of (nullptr when none).
const std::vector<double>* FindColumn(const CsvTable& table, std::initializer_list<const char*> names) {
  for (const char* name : names)
    if (const std::vector<double>* column = table.Find(name)) return column;
  return nullptr;
}

}  // namespace

Curve LoadCurve(const std::string& progress_csv) {
  const CsvTable table = ReadCsvTable(progress_csv);
  if (table.header.empty()) throw Error(Str(progress_csv, ": empty file"));
  // the namespaced metric keys, or the plain ones of runs written before them
  const std::vector<double>* iteration = FindColumn(table, {"time/iteration", "iteration"});
  const std::vector<double>* reward = FindColumn(table, {"rollout/ep_reward_mean", "ep_reward_mean"});
  if (iteration == nullptr) throw Error(Str(progress_csv, ": no 'time/iteration' (or 'iteration') column"));
  if (reward == nullptr) throw Error(Str(progress_csv, ": no 'rollout/ep_reward_mean' (or 'ep_reward_mean') column"));
  Curve curve;
  curve.iteration = *iteration;
  curve.reward = *reward;
  if (const std::vector<double>* c = FindColumn(table, {"rollout/shaped_reward_last_k_mean"})) curve.shaped_last_k = *c;
  if (const std::vector<double>* c = FindColumn(table, {"rollout/shaped_reward_before_last_k_mean"}))
    curve.shaped_before_last_k = *c;
  if (const std::vector<double>* c = FindColumn(table, {"train/kl", "kl"})) curve.kl = *c;
  return curve;
}

double FiniteMean(const std::vector<double>& values) {
  double sum = 0;
  int n = 0;
  for (double v : values)
    if (std::isfinite(v)) {
      sum += v;
      ++n;
    }
  return n > 0 ? sum / n : std::nan("");
}

double FinalReward(const Curve& curve, int last) {
  const size_t n = curve.reward.size();
  const size_t start = n > static_cast<size_t>(last) ? n - last : 0;
  double sum = 0;
  for (size_t i = start; i < n; ++i) sum += curve.reward[i];
  return n > start ? sum / static_cast<double>(n - start) : std::nan("");
}

double AreaUnderCurve(const Curve& curve) {
  double sum = 0;
  for (double r : curve.reward) sum += r;
  return curve.reward.empty() ? std::nan("") : sum / static_cast<double>(curve.reward.size());
}

double LargestKl(const Curve& curve) {
  double largest = std::nan("");
  for (double kl : curve.kl)
    if (std::isfinite(kl) && !(kl <= largest)) largest = kl;
  return largest;
}

bool IsFrozen(const Curve& curve) {
  const double largest = LargestKl(curve);
  return std::isfinite(largest) && largest < kFrozenKl;
}

ShapedRewardMeans ShapedRewardOf(const GroupSummary& group) {
  std::vector<double> last, before;
  for (const Curve& c : group.curves) {
    last.push_back(FiniteMean(c.shaped_last_k));
    before.push_back(FiniteMean(c.shaped_before_last_k));
  }
  return {FiniteMean(last), FiniteMean(before)};
}

std::vector<GroupSummary> SummarizeSweep(const std::string& sweep_dir, int* missing) {
  const std::vector<exp::RunSpec> runs = exp::ReadPlan(sweep_dir);
  std::vector<GroupSummary> groups;
  std::vector<std::vector<Curve>> curves;
  if (missing) *missing = 0;
  for (const exp::RunSpec& run : runs) {
    size_t g = 0;
    while (g < groups.size() && groups[g].label != run.label) ++g;
    if (g == groups.size()) {
      GroupSummary fresh;
      fresh.label = run.label;
      fresh.legend = run.legend;
      fresh.thor = run.config.algo != algos::Algo::kTrpo;
      fresh.k = run.config.horizon_k;
      fresh.horizon = run.config.horizon;
      groups.push_back(std::move(fresh));
      curves.emplace_back();
    }
    if (!RunDir::IsFinished(run.dir)) {
      if (missing) ++*missing;
      continue;
    }
    if (RunDir::IsDiverged(run.dir)) {
      ++groups[g].diverged;
      continue;
    }
    curves[g].push_back(LoadCurve(run.dir + "/progress.csv"));
    groups[g].seeds.push_back(run.seed);
  }
  for (size_t g = 0; g < groups.size(); ++g) {
    GroupSummary& s = groups[g];
    s.runs = static_cast<int>(curves[g].size());
    if (s.runs == 0) continue;
    size_t length = curves[g][0].reward.size();
    for (const Curve& c : curves[g]) length = std::min(length, c.reward.size());
    for (size_t i = 0; i < length; ++i) {
      std::vector<double> at;
      for (const Curve& c : curves[g]) at.push_back(c.reward[i]);
      double m, sd;
      MeanStd(at, &m, &sd);
      s.mean.push_back(m);
      s.std.push_back(sd);
    }
    for (const Curve& c : curves[g]) {
      s.finals.push_back(FinalReward(c));
      s.aucs.push_back(AreaUnderCurve(c));
    }
    s.largest_kl = std::nan("");
    for (const Curve& c : curves[g]) {
      if (IsFrozen(c)) ++s.frozen;
      const double kl = LargestKl(c);
      if (std::isfinite(kl) && !(kl <= s.largest_kl)) s.largest_kl = kl;
    }
    MeanStd(s.finals, &s.final_mean, &s.final_std);
    MeanStd(s.aucs, &s.auc_mean, &s.auc_std);
    s.curves = std::move(curves[g]);
  }
  return groups;
}

std::string WriteCurvesCsv(const std::string& sweep_dir, const std::vector<GroupSummary>& groups) {
  std::string csv = "configuration,seed,iteration,ep_reward_mean\n";
  for (const GroupSummary& s : groups)
    for (size_t r = 0; r < s.curves.size(); ++r)
      for (size_t i = 0; i < s.curves[r].reward.size(); ++i)
        csv += Str(s.label, ",", s.seeds[r], ",", FormatDouble(s.curves[r].iteration[i]), ",",
                   FormatDouble(s.curves[r].reward[i]), "\n");
  const std::string path = sweep_dir + "/curves.csv";
  WriteFileAtomic(path, csv);
  return path;
}

std::string SummaryTableText(const std::string& sweep_dir) {
  int missing = 0;
  const std::vector<GroupSummary> groups = SummarizeSweep(sweep_dir, &missing);
  std::string out = Printf("%-34s %5s %24s %24s\n", "configuration", "seeds", "final reward (mean±std)", "AUC (mean±std)");
  for (const GroupSummary& s : groups) {
    if (s.runs == 0) {
      out += Printf("%-34s %5d %24s %24s\n", s.legend.c_str(), 0, "-", "-");
      continue;
    }
    out += Printf("%-34s %5d %14.2f ± %-7.2f %14.2f ± %-7.2f\n", s.legend.c_str(), s.runs, s.final_mean, s.final_std,
                  s.auc_mean, s.auc_std);
  }
  if (missing > 0) out += Printf("(%d planned runs not finished)\n", missing);
  int diverged = 0;
  for (const GroupSummary& s : groups) diverged += s.diverged;
  if (diverged > 0) out += Printf("(%d runs diverged: counted, not averaged)\n", diverged);
  return out;
}

}  // namespace thor::report
