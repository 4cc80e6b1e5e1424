// Figures and reports of a sweep. Figures follow the paper's Figures 1-2: reward against iteration,
// the mean over seeds as a solid line and mean + std dotted, one colour per configuration; written as
// PNG and SVG with gnuplot (Debian's gnuplot-nox).
#ifndef THOR_REPORT_PLOT_H_
#define THOR_REPORT_PLOT_H_

#include <string>

namespace thor::report {

struct FigurePaths {
  std::string png;
  std::string svg;
};

// Writes <sweep_dir>/figure.{png,svg} (plus the gnuplot script and data under <sweep_dir>/plot/).
// Throws thor::Error if no run has finished or gnuplot fails.
FigurePaths PlotSweep(const std::string& sweep_dir);

// Writes <sweep_dir>/report.md: the set-up, the figure and the table of final reward and area under the
// curve per configuration (mean and std over seeds). Returns its path.
std::string WriteReport(const std::string& sweep_dir);

}  // namespace thor::report

#endif  // THOR_REPORT_PLOT_H_
