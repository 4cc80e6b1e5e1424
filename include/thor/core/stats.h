// Summary statistics and the few tests of significance shared by the library's reports.
#ifndef THOR_CORE_STATS_H_
#define THOR_CORE_STATS_H_

#include <vector>

namespace thor {

// Mean and population std of `x` (both NaN when `x` is empty). Two passes, so identical values give
// a std of exactly 0.
void MeanStd(const std::vector<double>& x, double* mean, double* std);

// The median of `values` (the mean of the middle two for an even count); NaN when empty.
double Median(std::vector<double> values);

// The regularized incomplete beta function I_x(a, b) for a, b > 0 and x in [0, 1] (NaN outside).
double RegularizedIncompleteBeta(double a, double b, double x);

// P(|T| >= |t|) for Student's t with `df` > 0 degrees of freedom (NaN for df <= 0 or a NaN t).
double StudentTTwoSidedP(double t, double df);

// The q-quantile of Student's t with `df` degrees of freedom, q in (0, 1) (NaN outside).
double StudentTQuantile(double q, double df);

// Holm's step-down adjustment of `p` (any order; NaN entries are no test and stay NaN): rejecting
// where the adjusted value is below alpha keeps the chance of any false rejection at most alpha.
std::vector<double> HolmAdjusted(const std::vector<double>& p);

// A paired t-test of mean(a_i - b_i) = 0. `n` < 2 leaves every other field NaN; identical pairs
// (sd 0) give p = 1 for a zero mean difference and 0 otherwise.
struct PairedTTest {
  int n = 0;
  double mean_difference, sd, se, t, df, p;
  double ci_low, ci_high;  // the 95% confidence interval of the mean difference
};
PairedTTest PairedT(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace thor

#endif  // THOR_CORE_STATS_H_
