#include "thor/core/stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "thor/core/check.h"

namespace thor {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The continued fraction of I_x(a, b) by the modified Lentz method; converges fast for
// x < (a + 1) / (a + b + 2), which the caller arranges by symmetry.
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-15;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double f = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    // even step
    double num = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + num * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + num / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    f *= d * c;
    // odd step
    num = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + num * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + num / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    f *= delta;
    if (std::fabs(delta - 1.0) < kEps) break;
  }
  return f;
}

}  // namespace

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

double Median(std::vector<double> values) {
  if (values.empty()) return kNaN;
  const size_t n = values.size(), mid = n / 2;
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(mid), values.end());
  const double upper = values[mid];
  if (n % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + std::ptrdiff_t(mid));
  return 0.5 * (lower + upper);
}

double RegularizedIncompleteBeta(double a, double b, double x) {
  if (!(a > 0) || !(b > 0) || !(x >= 0) || !(x <= 1)) return kNaN;
  if (x == 0 || x == 1) return x;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) +
                           b * std::log1p(-x);
  const double front = std::exp(log_front);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

double StudentTTwoSidedP(double t, double df) {
  if (!(df > 0) || std::isnan(t)) return kNaN;
  if (std::isinf(t)) return 0.0;
  return RegularizedIncompleteBeta(df / 2.0, 0.5, df / (df + t * t));
}

double StudentTQuantile(double q, double df) {
  if (!(q > 0) || !(q < 1) || !(df > 0)) return kNaN;
  if (q == 0.5) return 0.0;
  // P(T <= t) = 1 - p(t) / 2 for t > 0; bisect on t for the upper tail, mirror for the lower
  const double tail = q > 0.5 ? 2.0 * (1.0 - q) : 2.0 * q;  // two-sided p of the quantile
  double lo = 0.0, hi = 1.0;
  while (StudentTTwoSidedP(hi, df) > tail && hi < 1e300) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (StudentTTwoSidedP(mid, df) > tail ? lo : hi) = mid;
  }
  const double t = 0.5 * (lo + hi);
  return q > 0.5 ? t : -t;
}

std::vector<double> HolmAdjusted(const std::vector<double>& p) {
  std::vector<size_t> order;
  for (size_t i = 0; i < p.size(); ++i)
    if (!std::isnan(p[i])) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&p](size_t a, size_t b) { return p[a] < p[b]; });
  std::vector<double> adjusted(p.size(), kNaN);
  const double m = static_cast<double>(order.size());
  double running = 0.0;  // adjusted values may not decrease along the order
  for (size_t rank = 0; rank < order.size(); ++rank) {
    running = std::max(running, std::min(1.0, (m - static_cast<double>(rank)) * p[order[rank]]));
    adjusted[order[rank]] = running;
  }
  return adjusted;
}

PairedTTest PairedT(const std::vector<double>& a, const std::vector<double>& b) {
  THOR_CHECK_MSG(a.size() == b.size(), "paired samples of different sizes");
  PairedTTest r{};
  r.n = static_cast<int>(a.size());
  r.mean_difference = r.sd = r.se = r.t = r.df = r.p = r.ci_low = r.ci_high = kNaN;
  if (r.n < 2) return r;
  std::vector<double> d(a.size());
  for (size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  double mean, population_sd;
  MeanStd(d, &mean, &population_sd);
  r.mean_difference = mean;
  r.df = r.n - 1;
  r.sd = population_sd * std::sqrt(r.n / r.df);
  r.se = r.sd / std::sqrt(static_cast<double>(r.n));
  if (r.se == 0) {
    r.t = mean == 0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), mean);
    r.p = mean == 0 ? 1.0 : 0.0;
    r.ci_low = r.ci_high = mean;
    return r;
  }
  r.t = mean / r.se;
  r.p = StudentTTwoSidedP(r.t, r.df);
  const double half = StudentTQuantile(0.975, r.df) * r.se;
  r.ci_low = mean - half;
  r.ci_high = mean + half;
  return r;
}

}  // namespace thor
