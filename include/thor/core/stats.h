// Summary statistics shared by the library's reports.
#ifndef THOR_CORE_STATS_H_
#define THOR_CORE_STATS_H_

#include <vector>

namespace thor {

// Mean and population std of `x` (both NaN when `x` is empty). Two passes, so identical values give
// a std of exactly 0.
void MeanStd(const std::vector<double>& x, double* mean, double* std);

}  // namespace thor

#endif  // THOR_CORE_STATS_H_
