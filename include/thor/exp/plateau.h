// When a learning curve has stopped rising: the rule that decides how long an expert trains and
// whether an expert from elsewhere had converged (docs/method.md §10).
//
// At iteration n the curve is compared over its last two windows of W = min(window, n / 4) iterations
// (at least min_window; a curve too short for that has not shown a plateau): A, the iterations
// [n - W, n), and B, the W before them. With W at most a quarter of the curve, the learning that a
// curve's first half holds never enters the comparison. It has plateaued when
//   - A's mean is within ceiling_tolerance of the task's largest return (a curve at its ceiling
//     cannot rise, however noisy), or
//   - A's mean exceeds B's by no more than 2 standard errors of the difference (Welch's, treating
//     the iterations of a window as independent draws, which iterations that follow one another are
//     not: the SE is then too small, and the rule waits longer, never shorter), or
//   - by less than min_relative_gain of the reward's scale (max(|mean A|, |mean B|)): a rise that a
//     window this long resolves, but too small to matter.
// An expert trains for at least 4 windows (exp::ExpertMinIterations), then until the rule holds or its
// iteration cap; reaching the cap first is recorded as not plateaued, and such an expert does not pass
// the expert rule.
#ifndef THOR_EXP_PLATEAU_H_
#define THOR_EXP_PLATEAU_H_

#include <limits>
#include <string>
#include <vector>

#include "thor/core/json_config.h"

namespace thor::exp {

struct PlateauRule {
  int window = 50;                  // iterations per window W (fewer for curves shorter than 4 W)
  int min_window = 5;               // the shortest window compared
  double min_relative_gain = 0.01;  // a gain below this share of the scale is flat
  double ceiling = std::numeric_limits<double>::infinity();  // the task's largest return (inf: none)
  double ceiling_tolerance = 0.02;  // within this share of |ceiling| is at it

  // False, with a message naming the field, for a window below 2 or a negative tolerance.
  bool Validate(std::string* error) const;
  Json ToJson() const;
};

struct PlateauCheck {
  int iterations = 0;       // n: the curve's first n iterations were looked at
  int window = 0;           // W used
  bool enough = false;      // W >= min_window: the two windows exist
  bool plateaued = false;   // enough, and one of the three conditions holds
  std::string why;          // which condition holds, or why none does, with the numbers
  double last_mean = 0;     // mean of A
  double previous_mean = 0; // mean of B
  double gain = 0;          // last_mean - previous_mean
  double gain_se = 0;       // Welch's SE of the gain
};

// The rule applied to `rewards[0, n)` (n <= rewards.size()).
PlateauCheck CheckPlateauAt(const std::vector<double>& rewards, int n, const PlateauRule& rule);
// The rule applied to the whole curve.
PlateauCheck CheckPlateau(const std::vector<double>& rewards, const PlateauRule& rule);

}  // namespace thor::exp

#endif  // THOR_EXP_PLATEAU_H_
