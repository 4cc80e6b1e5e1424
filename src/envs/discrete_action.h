// Decoding of a Discrete(n) action passed as a one-element vector (private to src/envs).
#ifndef THOR_SRC_ENVS_DISCRETE_ACTION_H_
#define THOR_SRC_ENVS_DISCRETE_ACTION_H_

#include "thor/core/check.h"
#include "thor/core/types.h"

namespace thor::envs::internal {

// The integer index held by `action`; an action outside {0, ..., n-1} is a caller bug (the CLI
// validates user input with Space::Contains before stepping).
inline int DiscreteAction(const Eigen::Ref<const Vec>& action, int n) {
  THOR_DCHECK_EQ(action.size(), 1);
  const double value = action[0];
  const int index = static_cast<int>(value);
  THOR_CHECK_MSG(index >= 0 && index < n && static_cast<double>(index) == value,
                 "discrete action " << value << " is not an integer in [0, " << n << ")");
  return index;
}

// float32 rounding of a float64 value, stored back as a double (Gymnasium's float32 observations).
// The empty asm keeps the float in a register: GCC 12.2's SLP vectoriser with AVX (-march=native)
// folds a vectorised double -> float -> double round trip into a plain copy (wrong code, seen on
// Acrobot's observation), and the barrier stops that fold.
inline double Float32(double x) {
  float f = static_cast<float>(x);
  asm("" : "+x"(f));
  return static_cast<double>(f);
}

}  // namespace thor::envs::internal

#endif  // THOR_SRC_ENVS_DISCRETE_ACTION_H_
