#include "thor/report/setting_grid.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/stats.h"
#include "thor/report/claims.h"

namespace thor::report {
namespace {

const GroupSummary* FindGroup(const SweepSide& side, const std::string& label) {
  for (const GroupSummary& g : side.groups)
    if (g.label == label) return &g;
  return nullptr;
}

const exp::RunSpec* FirstRun(const SweepSide& side, const std::string& label, int seed) {
  for (const exp::RunSpec& r : side.plan)
    if (r.label == label && (seed < 0 || r.seed == seed)) return &r;
  return nullptr;
}

// A cell's areas and finals from per-seed values.
void SetAreas(const std::vector<double>& aucs, const std::vector<double>& finals, GridEntry* e) {
  double std = 0;
  MeanStd(aucs, &e->auc_mean, &std);
  e->auc_se = StandardError(std, static_cast<int>(aucs.size()));
  MeanStd(finals, &e->final_mean, &std);
}

// THOR as one method in one cell: its configurations of k > 1 averaged seed by seed, over the seeds
// every one of them finished.
GridEntry MethodEntryOf(const std::vector<const GroupSummary*>& groups) {
  std::vector<double> aucs, finals;
  for (int seed : groups.front()->seeds) {
    double auc = 0, final = 0;
    bool everywhere = true;
    for (const GroupSummary* g : groups) {
      const auto at = std::find(g->seeds.begin(), g->seeds.end(), seed);
      if (at == g->seeds.end()) {
        everywhere = false;
        break;
      }
      auc += g->aucs[size_t(at - g->seeds.begin())];
      final += g->finals[size_t(at - g->seeds.begin())];
    }
    if (!everywhere) continue;
    aucs.push_back(auc / double(groups.size()));
    finals.push_back(final / double(groups.size()));
  }
  GridEntry e;
  e.runs = static_cast<int>(aucs.size());
  bool all_frozen = true;
  e.largest_kl = NAN;
  for (const GroupSummary* g : groups) {
    all_frozen = all_frozen && g->frozen == g->runs;
    e.largest_kl = std::fmax(e.largest_kl, g->largest_kl);  // NaN (no column) ignored
  }
  e.frozen = all_frozen ? e.runs : 0;
  if (e.runs > 0) SetAreas(aucs, finals, &e);
  return e;
}

// The eligible cell of the largest mean area, the runner-up and whether they are apart.
void ChooseCell(GridRow* row) {
  for (int i = 0; i < static_cast<int>(row->cells.size()); ++i) {
    const GridEntry& e = row->cells[i];
    if (!e.eligible()) continue;
    if (row->chosen < 0 || e.auc_mean > row->cells[row->chosen].auc_mean) {
      row->runner_up = row->chosen;
      row->chosen = i;
    } else if (row->runner_up < 0 || e.auc_mean > row->cells[row->runner_up].auc_mean) {
      row->runner_up = i;
    }
  }
  if (row->chosen >= 0 && row->runner_up >= 0) {
    const GridEntry &a = row->cells[row->chosen], &b = row->cells[row->runner_up];
    const double se = std::hypot(a.auc_se, b.auc_se);
    row->within_noise = std::isfinite(se) && a.auc_mean - b.auc_mean <= 2 * se;
    row->tied = a.auc_mean == b.auc_mean;
  }
}

std::string Number(double v, int digits) { return std::isfinite(v) ? FormatFixed(v, digits) : std::string("–"); }

std::string Kl(double v) { return std::isfinite(v) ? FormatShort(v, 2) : std::string("–"); }

}  // namespace

SettingGrid BuildSettingGrid(const std::vector<SweepSide>& cells) {
  if (cells.size() < 2) throw Error(Str("a setting grid needs at least 2 sweeps, got ", cells.size()));
  for (const SweepSide& c : cells)
    if (c.plan.empty()) throw Error(Str("'", c.dir, "' plans no runs"));
  SettingGrid grid;
  grid.env = cells[0].plan.front().config.env;
  grid.horizon = cells[0].plan.front().config.horizon;
  for (const SweepSide& c : cells) {
    const algos::PolicySearchConfig& first = c.plan.front().config;
    if (first.env != grid.env || first.horizon != grid.horizon)
      throw Error(Str("'", c.dir, "' (", first.env, ", H = ", first.horizon, ") is not the task of '", cells[0].dir,
                      "' (", grid.env, ", H = ", grid.horizon, ")"));
    grid.dirs.push_back(c.dir);
  }

  std::set<int> seeds;
  for (const GroupSummary& g0 : cells[0].groups) {
    bool everywhere = true;
    for (const SweepSide& c : cells) everywhere = everywhere && FindGroup(c, g0.label);
    if (!everywhere) continue;
    GridRow row;
    row.label = g0.label;
    row.legend = g0.legend;
    for (const SweepSide& c : cells) {
      const GroupSummary& g = *FindGroup(c, g0.label);
      GridEntry e;
      e.runs = g.runs;
      e.frozen = g.frozen;
      e.largest_kl = g.largest_kl;
      SetAreas(g.aucs, g.finals, &e);
      row.cells.push_back(e);
      seeds.insert(g.seeds.begin(), g.seeds.end());
    }
    ChooseCell(&row);
    grid.rows.push_back(std::move(row));
  }
  if (grid.rows.empty()) throw Error(Str("the sweeps ", Join(grid.dirs), " share no configuration"));
  // THOR as one method, when the grid has two or more of its configurations of k > 1
  std::vector<std::string> method_labels, ks;
  for (const GridRow& r : grid.rows) {
    const GroupSummary& g = *FindGroup(cells[0], r.label);
    if (g.thor && g.k > 1) {
      method_labels.push_back(r.label);
      ks.push_back(std::to_string(g.k));
    }
  }
  if (method_labels.size() >= 2) {
    GridRow row;
    row.label = kThorMethodLabel;
    row.legend = Str("THOR as one method: the mean over k = ", Join(ks), ", seed by seed");
    for (const SweepSide& c : cells) {
      std::vector<const GroupSummary*> groups;
      for (const std::string& label : method_labels) groups.push_back(FindGroup(c, label));
      row.cells.push_back(MethodEntryOf(groups));
    }
    ChooseCell(&row);
    grid.rows.push_back(std::move(row));
  }
  grid.seeds.assign(seeds.begin(), seeds.end());

  // the settings in which some cell's runs differ from the first cell's, paired by configuration and seed
  for (size_t c = 1; c < cells.size(); ++c) {
    std::vector<std::pair<const exp::RunSpec*, const exp::RunSpec*>> pairs;
    for (const exp::RunSpec& r : cells[0].plan)
      if (const exp::RunSpec* other = FirstRun(cells[c], r.label, r.seed)) pairs.emplace_back(&r, other);
    for (const SettingDifference& d : DifferingSettings(pairs))
      if (std::find(grid.keys.begin(), grid.keys.end(), d.key) == grid.keys.end()) grid.keys.push_back(d.key);
  }
  for (const SweepSide& c : cells) {
    // a THOR run names every key a baseline's does, and the oracle besides
    const exp::RunSpec* run = FirstRun(c, grid.rows.front().label, -1);
    for (const GridRow& r : grid.rows)
      if (r.label != "trpo" && r.label != kThorMethodLabel) run = FirstRun(c, r.label, -1);
    Json config = run->config.ToJson();
    // the oracle is the run's file beside its config, as DifferingSettings names it
    if (!run->oracle_file.empty()) config["oracle"] = run->oracle_file;
    std::vector<std::string> values;
    for (const std::string& key : grid.keys) values.push_back(config.contains(key) ? config[key].dump() : "–");
    grid.values.push_back(std::move(values));
  }
  return grid;
}

std::string SettingGridMarkdown(const SettingGrid& g) {
  std::ostringstream md;
  std::vector<std::string> seeds;
  for (int s : g.seeds) seeds.push_back(std::to_string(s));
  md << "\n## Setting grid: `" << g.env << "`, H = " << g.horizon << ", seeds " << Join(seeds) << "\n\n"
     << "The cells (the run settings in which they differ";
  if (g.keys.empty()) md << ": none";
  md << "):\n\n";
  for (size_t c = 0; c < g.dirs.size(); ++c) {
    md << "- **" << char('A' + c) << "** `" << g.dirs[c] << "`";
    for (size_t k = 0; k < g.keys.size(); ++k) md << (k ? ", " : ": ") << "`" << g.keys[k] << "` " << g.values[c][k];
    md << "\n";
  }
  md << "\nEach entry is the mean area under the curve (mean reward over all iterations) ± its standard error "
        "over the seeds, then the final reward (mean of the last 10 iterations) and the largest KL step of any "
        "run; *frozen n/m* marks runs whose policy never moved (every KL step below 1e-12). A configuration is "
        "given the cell of its largest mean area among the cells where not all its runs are frozen. Where the grid "
        "has two or more THOR configurations of k > 1, a last row takes THOR as one method: per seed, the mean of "
        "their areas (and finals), over the seeds all of them finished.\n\n"
     << "| configuration |";
  for (size_t c = 0; c < g.dirs.size(); ++c) md << " " << char('A' + c) << " |";
  md << " chosen |\n|---|";
  for (size_t c = 0; c < g.dirs.size(); ++c) md << "---|";
  md << "---|\n";
  for (const GridRow& r : g.rows) {
    md << "| " << r.legend << " |";
    bool any_runs = false;
    for (size_t c = 0; c < r.cells.size(); ++c) {
      const GridEntry& e = r.cells[c];
      if (e.runs == 0) {
        md << " no finished run |";
        continue;
      }
      any_runs = true;
      md << " " << (static_cast<int>(c) == r.chosen ? "**" : "") << Number(e.auc_mean, 3) << " ± "
         << Number(e.auc_se, 3) << (static_cast<int>(c) == r.chosen ? "**" : "") << " (final " << Number(e.final_mean, 3)
         << ", KL ≤ " << Kl(e.largest_kl) << ")";
      if (e.frozen > 0) md << " *frozen " << e.frozen << "/" << e.runs << "*";
      md << " |";
    }
    if (r.chosen < 0) {
      md << (any_runs ? " none: frozen in every cell with a finished run |\n" : " none: no cell has a finished run |\n");
      continue;
    }
    md << " " << char('A' + r.chosen);
    if (r.tied)
      md << " (tied with " << char('A' + r.runner_up) << ": the first cell of the tie)";
    else if (r.runner_up >= 0)
      md << (r.within_noise ? Str(" (", char('A' + r.runner_up), " within 2 SE)") : Str(" (beyond 2 SE of ", char('A' + r.runner_up), ")"));
    md << " |\n";
  }
  return md.str();
}

Json SettingGridToJson(const SettingGrid& g) {
  Json cells = Json::array();
  for (size_t c = 0; c < g.dirs.size(); ++c) {
    Json settings = Json::object();
    for (size_t k = 0; k < g.keys.size(); ++k)
      settings[g.keys[k]] = Json::parse(g.values[c][k], nullptr, /*allow_exceptions=*/false);
    cells.push_back({{"dir", g.dirs[c]}, {"settings", settings}});
  }
  Json rows = Json::array();
  for (const GridRow& r : g.rows) {
    Json entries = Json::array();
    for (const GridEntry& e : r.cells) {
      // a cell without a finished run has no values
      const auto value = [&](double v) { return e.runs > 0 ? NumberOrNull(v) : Json(nullptr); };
      entries.push_back({{"runs", e.runs},
                         {"frozen", e.frozen},
                         {"largest_kl", value(e.largest_kl)},
                         {"auc_mean", value(e.auc_mean)},
                         {"auc_se", value(e.auc_se)},
                         {"final_mean", value(e.final_mean)}});
    }
    rows.push_back({{"label", r.label},
                    {"configuration", r.legend},
                    {"cells", entries},
                    {"chosen", r.chosen < 0 ? Json(nullptr) : Json(g.dirs[r.chosen])},
                    {"chosen_settings", r.chosen < 0 ? Json(nullptr) : cells[r.chosen]["settings"]},
                    {"runner_up_within_2se", r.within_noise},
                    {"tied", r.tied}});
  }
  return Json{{"env", g.env}, {"horizon", g.horizon}, {"seeds", g.seeds}, {"keys", g.keys}, {"cells", cells}, {"rows", rows}};
}

std::string WriteSettingGrid(const SettingGrid& grid, const std::string& out) {
  const std::string stem = out.ends_with(".md") ? out.substr(0, out.size() - 3) : out;
  WriteFileAtomic(stem + ".md", SettingGridMarkdown(grid));
  WriteFileAtomic(stem + ".json", SettingGridToJson(grid).dump(2) + "\n");
  return stem;
}

}  // namespace thor::report
