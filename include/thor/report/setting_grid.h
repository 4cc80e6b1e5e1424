// A small grid of run settings tried on one task (the critic's initialisation by the discount, say):
// one sweep per cell, each with the same configurations and seeds, the seeds kept apart from the
// figure's so that the choice is not made on the reported runs. Each configuration (TRPO-GAE, THOR at
// each k) is given the cell where its mean area under the curve is largest, so that every method is
// compared at its own best setting rather than all at one that may suit only some of them.
//
// Where the grid has two or more THOR configurations of k > 1, one more row takes THOR as one method:
// per seed the mean of those configurations' areas, so that one setting can be chosen for the method
// (the panel's oracle, say) as for a baseline.
//
// A cell where every run of a configuration is frozen (its policy never moved: IsFrozen) says nothing
// about that configuration's method, so it is never chosen for it while another cell is not frozen.
#ifndef THOR_REPORT_SETTING_GRID_H_
#define THOR_REPORT_SETTING_GRID_H_

#include <string>
#include <vector>

#include "thor/core/json_config.h"
#include "thor/report/sweep_comparison.h"

namespace thor::report {

// One configuration in one cell, over its finished runs.
struct GridEntry {
  int runs = 0;                 // finished, not diverged
  int frozen = 0;               // of those, runs whose policy never moved
  double largest_kl = 0;        // NaN without the column
  double auc_mean = 0, auc_se = 0;  // area under the curve (mean reward over iterations); SE over seeds
  double final_mean = 0;        // mean of the last 10 iterations' reward, over seeds
  bool eligible() const { return runs > 0 && frozen < runs; }
};

// The label of the row of THOR as one method.
inline constexpr const char* kThorMethodLabel = "thor_method";

struct GridRow {
  std::string label, legend;
  std::vector<GridEntry> cells;  // in the grid's cell order
  int chosen = -1;               // the cell of the largest mean area among eligible ones; -1 if none
  int runner_up = -1;            // the next eligible cell by mean area (-1 if none)
  bool within_noise = false;     // the runner-up's mean area within 2 SE (of the difference) of the chosen's
  bool tied = false;             // the runner-up's mean area equals the chosen's: the first such cell is taken
};

struct SettingGrid {
  std::string env;
  int horizon = 0;
  std::vector<std::string> dirs;               // the cells' sweep directories, as given
  std::vector<std::string> keys;               // the run settings that differ between cells
  std::vector<std::vector<std::string>> values;  // per cell, the value of each key (JSON text)
  std::vector<int> seeds;                      // the seeds any cell finished, ascending
  std::vector<GridRow> rows;                   // the configurations every cell plans, in the first cell's
                                               // order, then THOR as one method where it applies
};

// Throws when fewer than two cells are given, when they are of different tasks or horizons, or when
// they share no configuration.
SettingGrid BuildSettingGrid(const std::vector<SweepSide>& cells);

std::string SettingGridMarkdown(const SettingGrid& grid);
Json SettingGridToJson(const SettingGrid& grid);
// Writes <stem>.md and <stem>.json (`out` without a trailing ".md"); returns the stem.
std::string WriteSettingGrid(const SettingGrid& grid, const std::string& out);

}  // namespace thor::report

#endif  // THOR_REPORT_SETTING_GRID_H_
