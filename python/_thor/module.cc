// The _thor extension: THOR-cpp's envs, vectorised envs, policy search, oracle and demonstrations for
// Python. The package python/thor wraps it in Gymnasium's API; the library itself never prints.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "thor/core/error.h"
#include "thor/core/run_dir.h"

namespace thor::python {

Json ToJson(const py::handle& obj) {
  const py::object dumps = py::module_::import("json").attr("dumps");
  return Json::parse(dumps(obj).cast<std::string>());
}

py::object FromJson(const Json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

std::string CheckFailureMessage(const std::exception& e) {
  return std::string("internal error in THOR-cpp (please report it; the object that raised it may be left "
                     "in an undefined state): ") + e.what();
}

py::array VectorToArray(const double* data, Index n, bool float32) {
  if (float32) {
    py::array_t<float> out(n);
    float* p = out.mutable_data();
    for (Index i = 0; i < n; ++i) p[i] = static_cast<float>(data[i]);
    return out;
  }
  py::array_t<double> out(n);
  std::copy(data, data + n, out.mutable_data());
  return out;
}

py::array SamplesToArray(const Mat& m, bool float32) {
  // column-major d x n is the row-major (n, d) layout
  const std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(m.cols()), static_cast<py::ssize_t>(m.rows())};
  if (float32) {
    py::array_t<float> out(shape);
    float* p = out.mutable_data();
    const double* src = m.data();
    for (Index i = 0; i < m.size(); ++i) p[i] = static_cast<float>(src[i]);
    return out;
  }
  py::array_t<double> out(shape);
  std::copy(m.data(), m.data() + m.size(), out.mutable_data());
  return out;
}

}  // namespace thor::python

PYBIND11_MODULE(_thor, m) {
  m.doc() = "THOR-cpp: Truncated Horizon Policy Search (Sun, Bagnell, Boots 2018) for Python";
  // a failed THOR_CHECK inside a call from Python throws instead of aborting the interpreter
  thor::SetCheckFailuresThrow(true);
  // bad input reaches Python as ValueError with the library's message, a run directory another
  // process is running in as BlockingIOError (what fcntl.flock raises for a lock held elsewhere), a
  // failed check as RuntimeError
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const thor::RunDirInUse& e) {
      PyErr_SetString(PyExc_BlockingIOError, e.what());
    } catch (const thor::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const thor::CheckFailure& e) {
      PyErr_SetString(PyExc_RuntimeError, thor::python::CheckFailureMessage(e).c_str());
    }
  });
  // a hook for the tests: a THOR_CHECK that fails, to see it arrive as an exception
  m.def("_fail_check_for_test", [](int a, int b) { THOR_CHECK_EQ(a, b); }, pybind11::arg("a"), pybind11::arg("b"));
  thor::python::BindEnvs(m);
  thor::python::BindTrain(m);
  thor::python::BindData(m);
}
