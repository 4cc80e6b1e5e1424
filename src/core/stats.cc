#include "thor/core/stats.h"

#include <cmath>

namespace thor {

void MeanStd(const std::vector<double>& x, double* mean, double* std) {
  if (x.empty()) {
    *mean = *std = std::nan("");
    return;
  }
  double sum = 0;
  for (double v : x) sum += v;
  *mean = sum / static_cast<double>(x.size());
  double sq = 0;
  for (double v : x) sq += (v - *mean) * (v - *mean);
  *std = std::sqrt(sq / static_cast<double>(x.size()));
}

}  // namespace thor
