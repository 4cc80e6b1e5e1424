#include "thor/report/sweep_status.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/progress.h"
#include "thor/core/run_dir.h"
#include "thor/core/stats.h"
#include "thor/exp/sweep.h"

namespace thor::report {

namespace {

// Rows of a progress.csv after its header (0 when there is none).
int ProgressRows(const std::string& path) {
  std::ifstream in(path);
  int lines = 0;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) ++lines;
  return std::max(0, lines - 1);
}

// A JSON file's object, empty when the file is not there or holds no object.
Json ObjectIn(const std::string& path) {
  if (!FileExists(path)) return Json::object();
  try {
    const Json j = ReadJsonFile(path);
    return j.is_object() ? j : Json::object();
  } catch (const Error&) {
    return Json::object();
  }
}

// A string value of an object, "" when the key or the string is not there.
std::string StringIn(const Json& j, const char* key) {
  return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "";
}

}  // namespace

std::string SeedRanges(std::vector<int> seeds) {
  std::sort(seeds.begin(), seeds.end());
  std::string out;
  for (size_t i = 0; i < seeds.size();) {
    size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    if (!out.empty()) out += ", ";
    out += j == i ? Str(seeds[i]) : Str(seeds[i], "-", seeds[j]);
    i = j + 1;
  }
  return out;
}

std::string RunCounts(const std::map<std::string, int>& counts) {
  std::string text;
  for (const auto& [key, n] : counts) text += Str(text.empty() ? "" : ", ", key, " (", n, ")");
  return text.empty() ? std::string("none") : text;
}

SweepStatus ReadSweepStatus(const std::string& dir) {
  SweepStatus s;
  s.sweep_dir = exp::SweepDirOf(dir);
  std::vector<double> walls;
  std::vector<double> unfinished_fraction;  // of each run not finished, the share of its iterations left
  for (const exp::RunSpec& run : exp::ReadPlan(s.sweep_dir)) {
    auto it = std::find_if(s.configurations.begin(), s.configurations.end(),
                           [&](const ConfigurationStatus& c) { return c.label == run.label; });
    if (it == s.configurations.end()) {
      s.configurations.push_back({});
      it = s.configurations.end() - 1;
      it->label = run.label;
      it->legend = run.legend;
      it->iterations = run.config.iterations;
    }
    ++s.planned;
    if (RunDir::IsFinished(run.dir)) {
      ++s.finished;
      it->finished.push_back(run.seed);
      if (RunDir::IsDiverged(run.dir)) it->diverged.push_back(run.seed);
      // a finished run's summary parses (RunDir::IsFinished read its status)
      const Json summary = ReadJsonFile(run.dir + "/summary.json");
      const Json record = ObjectIn(run.dir + "/config.json");
      if (summary.contains("wall_s") && summary["wall_s"].is_number()) {
        const double wall_s = summary["wall_s"].get<double>();
        walls.push_back(wall_s);
        s.total_wall_s += wall_s;
        // the threads it ran on, as its config.json records them (a schedule key beside the config's)
        const Json config = record.value("config", Json::object());
        const bool threads_recorded = config.is_object() && config.contains("num_threads") &&
                                      config["num_threads"].is_number_integer();
        s.core_s += wall_s * (threads_recorded ? config["num_threads"].get<int>() : 1);
      }
      const std::string commit = summary.contains("commit") && summary["commit"].is_string() ? summary["commit"].get<std::string>() : "";
      ++s.commits[commit.empty() ? "unrecorded" : commit.substr(0, 12)];
      const std::string isa = StringIn(record, "vector_isa");
      ++s.vector_isas[isa.empty() ? "unrecorded" : isa];
      const std::string oracle = StringIn(record, "oracle_checksum");
      ++s.oracles[!oracle.empty() ? oracle : run.oracle_file.empty() ? "none" : "unrecorded"];
    } else if (FileExists(run.dir + "/state.json")) {
      const int done = ProgressRows(run.dir + "/progress.csv");
      it->partial.push_back({run.seed, done});
      unfinished_fraction.push_back(it->iterations > 0 ? std::max(0.0, 1.0 - double(done) / it->iterations) : 1.0);
    } else {
      it->missing.push_back(run.seed);
      unfinished_fraction.push_back(1.0);
    }
  }
  s.median_wall_s = walls.empty() ? std::numeric_limits<double>::quiet_NaN() : Median(walls);
  s.remaining_run_s = 0;
  for (double f : unfinished_fraction) s.remaining_run_s += f * s.median_wall_s;
  return s;
}

std::string SweepStatusText(const SweepStatus& s) {
  std::ostringstream out;
  out << s.sweep_dir << ": " << s.finished << " of " << s.planned << " planned runs finished";
  if (std::isfinite(s.median_wall_s)) out << ", median " << FormatDuration(s.median_wall_s) << " a run";
  out << "\n";
  out << Printf("  %-30s %9s  %s\n", "configuration", "finished", "seeds");
  for (const ConfigurationStatus& c : s.configurations) {
    std::string seeds = c.finished.empty() ? "" : "done " + SeedRanges(c.finished);
    if (!c.diverged.empty()) seeds += " (diverged " + SeedRanges(c.diverged) + ")";
    for (const PartialRun& p : c.partial)
      seeds += Str(seeds.empty() ? "" : "; ", "seed ", p.seed, " at iteration ", p.iterations_done, " of ", c.iterations);
    if (!c.missing.empty()) seeds += Str(seeds.empty() ? "" : "; ", "not started ", SeedRanges(c.missing));
    out << Printf("  %-30s %4zu / %-3d  %s\n", c.legend.c_str(), c.finished.size(), c.planned(), seeds.c_str());
  }
  out << "  finished runs by commit: " << RunCounts(s.commits) << "\n";
  out << "  by vector ISA: " << RunCounts(s.vector_isas) << "\n";
  out << "  by shaping oracle (its file's checksum): " << RunCounts(s.oracles) << "\n";
  if (s.total_wall_s > 0)
    out << "  wall time of the finished runs: " << FormatDuration(s.total_wall_s) << " in all, "
        << FormatFixed(s.core_s / 3600, 2) << " core-hours\n";
  if (s.finished < s.planned) {
    out << "  left: " << s.planned - s.finished << " runs";
    if (std::isfinite(s.remaining_run_s))
      out << ", about " << FormatDuration(s.remaining_run_s) << " of one run at a time at the median\n";
    else
      out << " (no finished run records its wall time)\n";
  }
  return out.str();
}

Json SweepStatusToJson(const SweepStatus& s) {
  Json configurations = Json::array();
  for (const ConfigurationStatus& c : s.configurations) {
    Json partial = Json::array();
    for (const PartialRun& p : c.partial) partial.push_back({{"seed", p.seed}, {"iterations_done", p.iterations_done}});
    configurations.push_back({{"label", c.label},       {"legend", c.legend},     {"iterations", c.iterations},
                              {"finished", c.finished}, {"diverged", c.diverged}, {"partial", partial},
                              {"missing", c.missing}});
  }
  return Json{{"sweep_dir", s.sweep_dir},
              {"planned", s.planned},
              {"finished", s.finished},
              {"configurations", configurations},
              {"commits", s.commits},
              {"vector_isas", s.vector_isas},
              {"oracles", s.oracles},
              {"median_wall_s", NumberOrNull(s.median_wall_s)},
              {"total_wall_s", s.total_wall_s},
              {"core_s", s.core_s},
              {"remaining_run_s", NumberOrNull(s.remaining_run_s)}};
}

}  // namespace thor::report
