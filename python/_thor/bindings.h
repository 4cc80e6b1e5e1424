// Shared pieces of the _thor extension: one Bind* function per source file, and the conversions
// between NumPy arrays and the library's types.
#ifndef THOR_PYTHON_BINDINGS_H_
#define THOR_PYTHON_BINDINGS_H_

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <mutex>
#include <string>

#include "thor/core/check.h"
#include "thor/core/check_failure.h"
#include "thor/core/json_config.h"
#include "thor/core/types.h"
#include "thor/envs/env.h"

namespace thor::python {

namespace py = pybind11;

void BindEnvs(py::module_& m);
void BindTrain(py::module_& m);
void BindData(py::module_& m);

// A Python object through json.dumps / json.loads (settings dicts, reports).
Json ToJson(const py::handle& obj);
py::object FromJson(const Json& j);

// A NumPy array of `n` doubles (float32 when `float32`), copied from `data`.
py::array VectorToArray(const double* data, Index n, bool float32);
// A (rows, cols) row-major array from the column-major cols x rows matrix `m` (one sample per column).
py::array SamplesToArray(const Mat& m, bool float32);

// One action for `space` of the task `id` into `out` (space.dim() entries). Discrete: a Python or
// NumPy integer (TypeError for other types, ValueError out of range); Box: an array-like of real
// numbers of shape (dim,), finite (ValueError for another shape or a non-finite value).
void ActionFromPython(const envs::Space& space, const std::string& id, const py::handle& action,
                      Eigen::Ref<Vec> out);

// Holds a handle's mutex for one call from Python. It is taken without the GIL when another thread has
// it: that thread may be stepping with the GIL released and need the GIL back to finish, so waiting
// for the mutex while holding the GIL would deadlock.
class HandleLock {
 public:
  explicit HandleLock(std::mutex& mutex) : lock_(mutex, std::try_to_lock) {
    if (!lock_.owns_lock()) {
      py::gil_scoped_release release;
      lock_.lock();
    }
  }

 private:
  std::unique_lock<std::mutex> lock_;
};

// The Python message of a failed THOR_CHECK (a bug in THOR-cpp, not in the caller's input).
std::string CheckFailureMessage(const std::exception& e);

// The observation dtype of a task ("float32" or "float64").
inline const char* ObsDtype(bool float32) { return float32 ? "float32" : "float64"; }

}  // namespace thor::python

#endif  // THOR_PYTHON_BINDINGS_H_
