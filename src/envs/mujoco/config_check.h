// Small helpers shared by the MuJoCo tasks' config validation (private to src/envs/mujoco).
#ifndef THOR_SRC_ENVS_MUJOCO_CONFIG_CHECK_H_
#define THOR_SRC_ENVS_MUJOCO_CONFIG_CHECK_H_

#include <cmath>
#include <string>

#include "thor/core/error.h"

namespace thor::envs::internal {

// Sets *error and returns false unless `ok`.
inline bool Expect(bool ok, std::string* error, const std::string& message) {
  if (!ok && error != nullptr) *error = message;
  return ok;
}

inline bool ValidVersion(int version, std::string* error) {
  return Expect(version == 4 || version == 5, error, Str("version must be 4 or 5, got ", version));
}

inline bool NonNegative(double value, const char* key, std::string* error) {
  return Expect(std::isfinite(value) && value >= 0.0, error,
                Str(key, " must be finite and >= 0, got ", value));
}

// Throws thor::Error naming the task if `config` does not validate.
template <typename Config>
const Config& Validated(const Config& config, const char* task) {
  std::string error;
  if (!config.Validate(&error)) throw Error(Str(task, ": ", error));
  return config;
}

// numpy-scalar `x**2`: libm pow, which GCC would otherwise rewrite as x*x (docs/tasks.md §12.13).
inline double PowSquare(double x) {
  static volatile double two = 2.0;
  return std::pow(x, two);
}

}  // namespace thor::envs::internal

#endif  // THOR_SRC_ENVS_MUJOCO_CONFIG_CHECK_H_
