// thor.train: the policy search of `thor train` (same config, same validation) on a registered task
// or on a Python env stepped through callbacks, with a per-iteration progress callback and Ctrl-C.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "bindings.h"
#include "oracle_handle.h"
#include "python_env.h"
#include "thor/algos/policy_search.h"
#include "thor/algos/run_oracle.h"
#include "thor/core/error.h"

namespace thor::python {
namespace {

// settings: the config's keys and the schedule's (validated as `thor train` validates them);
// env: a registered id (str) or a Python env (instance, or `make_env` callable making copies).
py::dict Train(const py::dict& settings, const py::object& env, const py::object& make_env,
               const py::object& oracle, const std::string& out_dir, const py::object& progress, bool overwrite,
               const std::string& init_policy) {
  algos::RunSettings stated = algos::RunSettingsFromJson(ToJson(settings), "thor.train");
  algos::PolicySearchConfig& config = stated.config;
  const algos::RunSchedule& schedule = stated.schedule;
  const bool python_env = !py::isinstance<py::str>(env) || !make_env.is_none();

  // the env factory and the resolved config
  envs::EnvFactory factory;
  if (python_env) {
    const py::object sample = make_env.is_none() ? env : make_env();
    const PythonEnvInfo info = DescribePythonEnv(sample, config.horizon);
    if (!settings.contains("env")) config.env = info.spec.id;
    if (make_env.is_none() && config.num_envs > 1)
      throw Error(Str("num_envs = ", config.num_envs, " needs a class or function making env copies, not one env instance"));
    if (schedule.num_threads > 1) throw Error("a Python env is stepped under the GIL: num_threads must be 1");
    factory = PythonEnvFactory(make_env.is_none() ? env : py::object(py::none()), make_env, info);
    config = algos::Resolve(config, info.spec.max_episode_steps);
  } else {
    config.env = env.cast<std::string>();
    config = algos::ResolveBuiltin(config);
    factory = algos::BuiltinEnvFactory(config);
  }

  // V^e: a file, read as `thor train --oracle` reads it, or an Oracle object (held by `oracle` for the
  // call); the search checks either against the run's task, discount and H
  algos::RunOracle run_oracle;
  if (py::isinstance<py::str>(oracle))
    run_oracle = algos::RunOracle::File(oracle.cast<std::string>());
  else if (!oracle.is_none())
    run_oracle = oracle.cast<const OracleHandle&>().AsRunOracle();
  std::string error;
  if (!config.Validate(&error)) throw Error("thor.train: " + error);
  algos::RunOptions options;

  options.out_dir = out_dir.empty() ? "runs/" + algos::RunName(config) : out_dir;
  options.command_line = "thor.train (Python)";
  options.overwrite = overwrite;
  options.init_policy = init_policy;
  options.schedule = schedule;
  options.on_iteration = [&](const algos::IterationStats& stats) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C
    if (progress.is_none()) return;
    // the row's progress.csv columns, named by the same field table RecordMetrics writes
    py::dict d;
    algos::IterationStats::Fields(stats, [&](const char* key, const auto& value, Range = {}) {
      d[py::str(key)] = double(value);
    });
    progress(d);
  };
  algos::RunResult result;
  {
    py::gil_scoped_release release;
    result = algos::RunPolicySearch(config, factory, run_oracle, options);
  }
  py::dict out;
  out["run_dir"] = options.out_dir;
  // the files' form: the learner's keys and the schedule's (a finished run's as it recorded them)
  out["config"] = FromJson(algos::RunSettingsJson(result.config, result.schedule));
  out["oracle"] = FromJson(run_oracle.ToJson());
  out["diverged"] = result.diverged;
  out["wall_s"] = result.wall_s;
  out["already_finished"] = result.already_finished;
  return out;
}

}  // namespace

void BindTrain(py::module_& m) {
  m.def("train", &Train, py::arg("settings"), py::arg("env"), py::arg("make_env") = py::none(),
        py::arg("oracle") = py::none(), py::arg("out_dir") = "", py::arg("progress") = py::none(),
        py::arg("overwrite") = false, py::arg("init_policy") = "",
        "Runs the policy search; returns run_dir, the resolved config, the oracle (None, or its file or object "
        "label with its task), diverged, wall_s and already_finished (the directory held a finished run of these "
        "settings, returned as it is).");
  m.def("resolve_config",
        [](const py::dict& settings) {
          const algos::RunSettings stated = algos::RunSettingsFromJson(ToJson(settings), "thor.train");
          return FromJson(algos::RunSettingsJson(algos::ResolveBuiltin(stated.config), stated.schedule));
        },
        py::arg("settings"), "The resolved config of a run on a registered task (H and k explicit).");
}

}  // namespace thor::python
