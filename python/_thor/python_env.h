// A Python object with Gymnasium's reset/step/spaces API as a thor::envs::Env, so the C++ policy
// search steps a user's own task through callbacks (each call takes the GIL).
//   reset(seed=s) with s drawn from the env's C++ stream (so runs are reproducible); step(a) with an
//   int for a Discrete action space and a NumPy array of the space's dtype for a Box, clipped to the
//   box (the rollout keeps the policy's unclipped action for the gradient). A non-finite observation
//   or reward throws thor::Error naming the env, the call, the step and the value. The C++ time
//   limit H truncates; the Python env's own truncated flag is kept as well. No simulator state
//   (state_dim 0): the policy search never needs it.
#ifndef THOR_PYTHON_PYTHON_ENV_H_
#define THOR_PYTHON_PYTHON_ENV_H_

#include <pybind11/pybind11.h>

#include <string>

#include "thor/envs/env.h"
#include "thor/envs/registry.h"

namespace thor::python {

namespace py = pybind11;

// The spaces, id and horizon of a Python env (horizon 0: its spec's max_episode_steps, else an
// error). Throws thor::Error for unsupported spaces (only 1-D Box and Discrete with start 0).
struct PythonEnvInfo {
  envs::EnvSpec spec;
  envs::Space observation_space;
  envs::Space action_space;
  bool float32_observations = false;
  py::object action_dtype;  // NumPy dtype of Box actions
};
PythonEnvInfo DescribePythonEnv(const py::handle& env, int horizon);

// Factory of env copies: `make` is a callable returning a new env, or None to return `instance` every
// time (the caller allows one copy only: num_envs = 1).
envs::EnvFactory PythonEnvFactory(py::object instance, py::object make, const PythonEnvInfo& info);

}  // namespace thor::python

#endif  // THOR_PYTHON_PYTHON_ENV_H_
