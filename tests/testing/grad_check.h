// Central-difference gradient checks in double precision: relative error with an absolute floor,
// reporting the worst index, and refusing an FD result identical to the analytic one (which would
// mean the check compared a value with itself).
#ifndef THOR_TESTING_GRAD_CHECK_H_
#define THOR_TESTING_GRAD_CHECK_H_

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "thor/core/types.h"

namespace thor::testing {

// Gradient of f at x by central differences with step h.
inline Vec FiniteDifferenceGradient(const std::function<double(const Vec&)>& f, const Vec& x,
                                    double h = 1e-6) {
  Vec g(x.size());
  Vec y = x;
  for (Index i = 0; i < x.size(); ++i) {
    y[i] = x[i] + h;
    const double fp = f(y);
    y[i] = x[i] - h;
    const double fm = f(y);
    y[i] = x[i];
    g[i] = (fp - fm) / (2.0 * h);
  }
  return g;
}

// Expects |analytic - fd| <= tol * max(|analytic|, |fd|, floor) elementwise.
inline void ExpectGradientsClose(const Vec& analytic, const Vec& fd, double tol = 1e-6,
                                 double floor = 1e-4) {
  ASSERT_EQ(analytic.size(), fd.size());
  double worst = 0.0;
  Index worst_i = -1;
  for (Index i = 0; i < analytic.size(); ++i) {
    const double scale = std::max({std::abs(analytic[i]), std::abs(fd[i]), floor});
    const double err = std::abs(analytic[i] - fd[i]) / scale;
    if (err > worst) {
      worst = err;
      worst_i = i;
    }
  }
  EXPECT_LE(worst, tol) << "worst index " << worst_i << ": analytic " << analytic[worst_i] << " fd "
                        << fd[worst_i];
  EXPECT_FALSE(analytic == fd) << "FD result identical to the analytic one";
  EXPECT_GT(analytic.norm(), 0.0) << "zero gradient: the check would be vacuous";
}

}  // namespace thor::testing

#endif  // THOR_TESTING_GRAD_CHECK_H_
