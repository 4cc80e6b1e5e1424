#include "thor/exp/plateau.h"

#include <algorithm>
#include <cmath>

#include "thor/core/check.h"
#include "thor/core/format.h"

namespace thor::exp {
namespace {

// Mean and sample variance of values[begin, end).
void MeanVar(const std::vector<double>& values, int begin, int end, double* mean, double* var) {
  double sum = 0;
  for (int i = begin; i < end; ++i) sum += values[size_t(i)];
  *mean = sum / (end - begin);
  double sq = 0;
  for (int i = begin; i < end; ++i) sq += (values[size_t(i)] - *mean) * (values[size_t(i)] - *mean);
  *var = end - begin > 1 ? sq / (end - begin - 1) : 0.0;
}

}  // namespace

bool PlateauRule::Validate(std::string* error) const {
  if (min_window < 2 || window < min_window) {
    *error = Str("plateau window must be >= min_window >= 2 iterations, got window ", window, " and min_window ",
                 min_window);
    return false;
  }
  if (!(min_relative_gain >= 0) || !(ceiling_tolerance >= 0)) {
    *error = Str("plateau min_relative_gain and ceiling_tolerance must be >= 0, got ", min_relative_gain, " and ",
                 ceiling_tolerance);
    return false;
  }
  return true;
}

Json PlateauRule::ToJson() const {
  Json j = {{"window", window}, {"min_window", min_window}, {"min_relative_gain", min_relative_gain}, {"ceiling_tolerance", ceiling_tolerance}};
  // JSON has no infinity: a task without a ceiling records none
  if (std::isfinite(ceiling)) j["ceiling"] = ceiling;
  return j;
}

PlateauCheck CheckPlateauAt(const std::vector<double>& rewards, int n, const PlateauRule& rule) {
  THOR_CHECK_LE(size_t(n), rewards.size());
  PlateauCheck c;
  c.iterations = n;
  const int w = std::min(rule.window, n / 4);
  c.window = w;
  if (w < rule.min_window) {
    c.why = Str("too short: ", n, " iterations, fewer than 4 windows of ", rule.min_window);
    return c;
  }
  c.enough = true;
  double var_a, var_b;
  MeanVar(rewards, n - w, n, &c.last_mean, &var_a);
  MeanVar(rewards, n - 2 * w, n - w, &c.previous_mean, &var_b);
  c.gain = c.last_mean - c.previous_mean;
  c.gain_se = std::sqrt(var_a / w + var_b / w);
  const double scale = std::max(std::abs(c.last_mean), std::abs(c.previous_mean));
  const std::string numbers = Str("mean of the last ", w, " iterations ", FormatShort(c.last_mean, 5), ", of the ", w,
                                  " before ", FormatShort(c.previous_mean, 5), ": gain ", FormatShort(c.gain, 4),
                                  " ± ", FormatShort(c.gain_se, 3), " (SE)");
  if (std::isfinite(rule.ceiling) && c.last_mean >= rule.ceiling - rule.ceiling_tolerance * std::abs(rule.ceiling)) {
    c.plateaued = true;
    c.why = Str("at the ceiling ", FormatShort(rule.ceiling, 5), " (within ", FormatShort(100 * rule.ceiling_tolerance, 3),
                "%); ", numbers);
  } else if (c.gain <= 2 * c.gain_se) {
    c.plateaued = true;
    c.why = Str("no gain beyond 2 SE; ", numbers);
  } else if (c.gain < rule.min_relative_gain * scale) {
    c.plateaued = true;
    c.why = Str("gain below ", FormatShort(100 * rule.min_relative_gain, 3), "% of ", FormatShort(scale, 5), "; ",
                numbers);
  } else {
    c.why = Str("still rising; ", numbers);
  }
  return c;
}

PlateauCheck CheckPlateau(const std::vector<double>& rewards, const PlateauRule& rule) {
  return CheckPlateauAt(rewards, int(rewards.size()), rule);
}

}  // namespace thor::exp
