#include "thor/report/plot.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "thor/algos/oracle_file.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/json_config.h"
#include "thor/core/logger.h"
#include "thor/core/progress.h"
#include "thor/core/run_dir.h"
#include "thor/exp/oracle_discounts.h"
#include "thor/exp/sweep.h"
#include "thor/report/claims.h"
#include "thor/report/curves.h"
#include "thor/report/oracle_check_section.h"
#include "thor/report/sweep_status.h"

namespace thor::report {
namespace {

// The colour cycle of the figures (colour-blind friendly, Okabe-Ito).
constexpr const char* kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                    "#E69F00", "#56B4E9", "#000000", "#F0E442"};

std::string QuoteGnuplot(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

FigurePaths PlotSweep(const std::string& sweep_dir) {
  Json config;
  exp::ReadPlan(sweep_dir, &config);
  const std::vector<GroupSummary> groups = SummarizeSweep(sweep_dir);
  const std::string plot_dir = sweep_dir + "/plot";
  MakeDirs(plot_dir);

  std::ostringstream script;
  const std::string title = config.value("title", config.value("env", std::string("sweep")));
  // the title is centred on the whole image, not over the plot area, which the key outside narrows:
  // a figure's long title would run off the image's left edge
  script << "set label 1 " << QuoteGnuplot(title) << " at screen 0.5, screen 0.96 center\nset tmargin 3\n"
         << "set xlabel \"iteration\"\nset ylabel \"undiscounted episode reward\"\n"
         << "set key outside right top vertical\nset grid\n";
  std::ostringstream plots;
  int shown = 0;
  for (size_t g = 0; g < groups.size(); ++g) {
    const GroupSummary& s = groups[g];
    if (s.runs == 0) continue;
    const std::string data = plot_dir + "/" + s.label + ".dat";
    std::ostringstream rows;
    rows << "# iteration mean mean+std (" << s.runs << " seeds)\n";
    for (size_t i = 0; i < s.mean.size(); ++i)
      rows << i << " " << FormatDouble(s.mean[i]) << " " << FormatDouble(s.mean[i] + s.std[i]) << "\n";
    WriteFileAtomic(data, rows.str());
    const char* colour = kColours[shown % (sizeof(kColours) / sizeof(kColours[0]))];
    plots << (shown ? ", \\\n  " : "plot ") << QuoteGnuplot(data) << " using 1:2 with lines lw 2 lc rgb \""
          << colour << "\" title " << QuoteGnuplot(Str(s.legend, " (", s.runs, " seeds)")) << ", \\\n  "
          << QuoteGnuplot(data) << " using 1:3 with lines lw 1.5 dt 3 lc rgb \"" << colour
          << "\" notitle";
    ++shown;
  }
  if (shown == 0) throw Error(Str(sweep_dir, ": no finished run to plot"));
  FigurePaths paths{sweep_dir + "/figure.png", sweep_dir + "/figure.svg"};
  const std::string body = plots.str() + "\n";
  // both images are drawn to temporary names and renamed, so a failed plot leaves no half image
  const std::string full = script.str() + "set terminal pngcairo size 1100,600 enhanced font \"Sans,11\"\n" +
                           "set output " + QuoteGnuplot(paths.png + ".tmp") + "\n" + body +
                           "set terminal svg size 1100,600 dynamic enhanced font \"Sans,11\"\n" +
                           "set output " + QuoteGnuplot(paths.svg + ".tmp") + "\n" + body + "unset output\n";
  const std::string script_path = plot_dir + "/figure.gp";
  WriteFileAtomic(script_path, full);
  const std::string command = "gnuplot " + script_path + " 2>" + plot_dir + "/gnuplot.log";
  if (std::system(command.c_str()) != 0)
    throw Error(Str("gnuplot failed on ", script_path, " (see ", plot_dir, "/gnuplot.log; is gnuplot-nox installed?)"));
  if (std::rename((paths.png + ".tmp").c_str(), paths.png.c_str()) != 0 ||
      std::rename((paths.svg + ".tmp").c_str(), paths.svg.c_str()) != 0)
    throw Error(Str("gnuplot did not write ", paths.png, " and ", paths.svg));
  return paths;
}

namespace {

// Where the shaped reward goes: its mean in the last k steps before the time limit against the steps
// before them, per THOR configuration (a stationary oracle cannot know that the value goes to 0 at H,
// docs/method.md §3).
std::string ShapedRewardSection(const std::vector<GroupSummary>& groups) {
  std::ostringstream md;
  bool any = false;
  for (const GroupSummary& s : groups) {
    if (!s.thor || s.curves.empty() || s.curves[0].shaped_last_k.empty()) continue;
    if (!any)
      md << "\n## Shaped reward near the time limit\n\nMean shaped reward r + gamma V^e(s') - V^e(s) per "
            "step over every iteration's batch, averaged over seeds: in the last k steps before H (t >= H - k) "
            "and before them; – where no step got there.\n\n| configuration | last k steps | before |\n"
            "|---|---|---|\n";
    any = true;
    const ShapedRewardMeans shaped = ShapedRewardOf(s);
    auto cell = [](double v) { return std::isfinite(v) ? FormatShort(v, 3) : std::string("–"); };
    md << "| " << s.legend << " | " << cell(shaped.last_k) << " | " << cell(shaped.before_last_k) << " |\n";
  }
  return md.str();
}

// The wall time and core-hours of the expert that a `thor reproduce` output's oracle came from, as a
// sentence ("" when `expert_dir` holds no finished expert recording its wall time).
std::string ExpertCost(const std::filesystem::path& expert_dir) {
  if (!RunDir::IsFinished(expert_dir.string())) return "";
  const Json summary = ReadJsonFile((expert_dir / "summary.json").string());
  if (!summary.contains("wall_s") || !summary["wall_s"].is_number()) return "";
  const double wall_s = summary["wall_s"].get<double>();
  const int threads = ReadJsonFile((expert_dir / "config.json").string()).at("config").value("num_threads", 1);
  return Str(" The oracle's expert: ", FormatDuration(wall_s), ", ", FormatFixed(wall_s * threads / 3600, 2),
             " core-hours.");
}

// Which oracle shaped the finished runs, against the one a `thor reproduce` output holds now, as
// sentences: a run records its oracle file's checksum, not the path's content at report time.
std::string OracleProvenance(const SweepStatus& s, const std::filesystem::path& oracle_file) {
  std::string text = Str(" By shaping oracle (each run's `config.json` `oracle_checksum`, unrecorded before that field; "
                         "none: no oracle): ", RunCounts(s.oracles), ".");
  if (!FileExists(oracle_file.string())) return text;
  std::string checksum;
  try {
    checksum = algos::ReadOracleFile(oracle_file.string()).checksum;
  } catch (const Error& e) {
    return text + Str(" The oracle in oracle/", oracle_file.filename().string(), " does not read: ", e.what(), ".");
  }
  int shaped = 0, other = 0;
  for (const auto& [key, count] : s.oracles) {
    if (key == "none") continue;
    shaped += count;
    if (key != "unrecorded" && key != checksum) other += count;
  }
  const auto same = s.oracles.find(checksum);
  text += Str(" The oracle in oracle/", oracle_file.filename().string(), " has checksum ", checksum, "; ",
              same == s.oracles.end() ? 0 : same->second, " of the ", shaped, " runs shaped by an oracle record it");
  if (other > 0) text += Str(", and ", other, other == 1 ? " records" : " record", " another oracle's: not shaped by this one");
  return text + ".";
}

// Which binaries made the finished runs: runs of one commit on other vector instructions, or of
// commits with the same numbers, are named so that a reader can tell one set of numbers from several.
std::string ProvenanceSection(const std::string& sweep_dir) {
  const SweepStatus s = ReadSweepStatus(sweep_dir);
  std::ostringstream md;
  md << "\n## Provenance\n\n" << s.finished << " of " << s.planned << " planned runs finished. By commit: " << RunCounts(s.commits)
     << "; by vector instructions (each run's `config.json`; unrecorded before that field): " << RunCounts(s.vector_isas) << ".";
  if (std::isfinite(s.median_wall_s)) md << " Median wall time of a run: " << FormatFixed(s.median_wall_s, 1) << " s.";
  if (s.total_wall_s > 0)
    md << " Cost as measured: " << FormatDuration(s.total_wall_s) << " of wall time in all, "
       << FormatFixed(s.core_s / 3600, 2) << " core-hours (each run's wall time times its worker threads; runs "
       << "that shared the machine with others count their slower wall time).";
  const std::filesystem::path oracle_dir = std::filesystem::path(exp::SweepDirOf(sweep_dir)).parent_path() / "oracle";
  md << OracleProvenance(s, exp::OracleFileOfSweep(oracle_dir.string(), exp::SweepDirOf(sweep_dir)));
  md << ExpertCost(oracle_dir / "expert");
  md << "\n";
  return md.str();
}

}  // namespace

std::string WriteReport(const std::string& sweep_dir) {
  Json config;
  // the plan, not the config, knows the seeds: `--seeds N` overrides the config's count
  std::set<int> seeds;
  for (const exp::RunSpec& run : exp::ReadPlan(sweep_dir, &config)) seeds.insert(run.seed);
  int missing = 0;
  const std::vector<GroupSummary> groups = SummarizeSweep(sweep_dir, &missing);
  std::ostringstream md;
  md << "# " << config.value("title", config.value("figure", std::string("Sweep"))) << "\n\n";
  md << "Task `" << config.value("env", std::string("?")) << "`, horizon H = "
     << config.value("horizon", 0) << " (0 = the task's default), " << config.value("batch", 0)
     << " steps per iteration, " << config.value("iterations", 0) << " iterations, "
     << seeds.size() << " seeds planned";
  if (missing > 0) md << " (" << missing << " runs not finished: left out below)";
  md << ".\n\n";
  if (FileExists(sweep_dir + "/figure.png"))
    md << "![learning curves](figure.png)\n\nSolid: mean over seeds; dotted: mean + std.\n\n";
  int diverged = 0, frozen = 0;
  for (const GroupSummary& s : groups) {
    diverged += s.diverged;
    frozen += s.frozen;
  }
  md << "| configuration | seeds | final reward (mean ± std) | area under curve (mean ± std) | largest KL step |"
     << (frozen > 0 ? " frozen |" : "") << (diverged > 0 ? " diverged |" : "") << "\n|---|---|---|---|---|"
     << (frozen > 0 ? "---|" : "") << (diverged > 0 ? "---|" : "") << "\n";
  for (const GroupSummary& s : groups) {
    const std::string extra = Str(frozen > 0 ? Str(" ", s.frozen, " |") : "", diverged > 0 ? Str(" ", s.diverged, " |") : "");
    if (s.runs == 0) {
      md << "| " << s.legend << " | 0 | – | – | – |" << extra << "\n";
      continue;
    }
    md << "| " << s.legend << " | " << s.runs << " | " << FormatFixed(s.final_mean, 2) << " ± " << FormatFixed(s.final_std, 2)
       << " | " << FormatFixed(s.auc_mean, 2) << " ± " << FormatFixed(s.auc_std, 2) << " | "
       << (std::isfinite(s.largest_kl) ? FormatShort(s.largest_kl, 3) : "–") << " |" << extra << "\n";
  }
  if (frozen > 0)
    md << "\n" << frozen << " runs are frozen: their policy never changed (every KL step below "
       << FormatShort(kFrozenKl, 3) << "), so their ending says nothing about their method; no claim rests on them.\n";
  if (diverged > 0)
    md << "\n" << diverged << " runs diverged (non-finite parameters, losses or rewards): they are counted in the last "
       << "column and left out of the means.\n";
  md << "\nFinal reward: mean of the last 10 iterations' mean episode reward. Area under curve: the mean "
        "over all iterations of the mean episode reward (the area divided by the number of iterations). "
        "Rewards are the task's own, undiscounted.\n";
  const std::vector<Claim> claims = EvaluateClaims(groups);
  md << "\n## Claims\n\nEach claim of the paper that this sweep can decide, from the table above (SE: standard "
        "error of the difference of the means over seeds; significant when the difference exceeds 2 SE). A "
        "claim cannot be decided when a side it compares is frozen or both sides are the same constant on "
        "every seed.\n\n";
  for (const Claim& c : claims) {
    if (!c.applicable) continue;
    md << "- **" << Verdict(c) << "**: " << c.statement << ". "
       << (c.decided ? "" : Str("Because ", c.undecided_why, ". ")) << c.evidence << ".\n";
  }
  WriteFileAtomic(sweep_dir + "/claims.json", ClaimsToJson(claims).dump(2) + "\n");
  WriteCurvesCsv(sweep_dir, groups);
  md << "\nPer-seed curves: [curves.csv](curves.csv) (configuration, seed, iteration, reward).\n";
  md << ShapedRewardSection(groups);
  md << OracleCheckSection(sweep_dir);
  // the table that chose the oracle's form, which `thor compare-forms` writes into both sweeps
  if (FileExists(sweep_dir + "/oracle_form.md")) md << ReadFile(sweep_dir + "/oracle_form.md");
  const std::string oracle_file = sweep_dir + "/oracle_accuracy.json";
  if (FileExists(oracle_file)) {
    const Json accuracy = ReadJsonFile(oracle_file);
    md << "\n## Oracle\n\n| quantity | value |\n|---|---|\n";
    for (auto it = accuracy.begin(); it != accuracy.end(); ++it)
      md << "| " << it.key() << " | " << it.value().dump() << " |\n";
  }
  const std::string env = config.value("env", std::string());
  if (env.rfind("SR-", 0) == 0)
    md << "\nSparse-reward task: this project's definition (docs/tasks.md §10): reward 0 on every step and +1 "
          "on the step that reaches H without failure, so an episode's return is its success.\n";
  md << ProvenanceSection(sweep_dir);
  const std::string path = sweep_dir + "/report.md";
  WriteFileAtomic(path, md.str());
  return path;
}

}  // namespace thor::report
