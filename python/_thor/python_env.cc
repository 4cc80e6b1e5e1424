#include "python_env.h"

#include <pybind11/numpy.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "thor/core/error.h"

namespace thor::python {
namespace {

constexpr int kSignalCheckSteps = 256;  // Ctrl-C is looked at every this many steps

std::string Repr(const py::handle& obj) { return py::repr(obj).cast<std::string>(); }

// A 1-D Box or a Discrete space starting at 0.
envs::Space SpaceFromPython(const py::handle& space, const std::string& what, py::object* dtype) {
  if (py::hasattr(space, "n")) {
    if (py::hasattr(space, "start") && py::int_(space.attr("start")).cast<long long>() != 0)
      throw Error(Str(what, " ", Repr(space), ": a Discrete space must start at 0"));
    return envs::Space::Discrete(py::int_(space.attr("n")).cast<int>());
  }
  if (!py::hasattr(space, "low") || !py::hasattr(space, "high"))
    throw Error(Str(what, " ", Repr(space), " is neither a Box (low, high) nor a Discrete (n)"));
  const auto low = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(space.attr("low"));
  const auto high = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(space.attr("high"));
  if (!low || !high || low.ndim() != 1 || high.ndim() != 1 || low.size() != high.size() || low.size() < 1)
    throw Error(Str(what, " ", Repr(space), ": only one-dimensional Box spaces are supported"));
  if (dtype != nullptr) *dtype = py::hasattr(space, "dtype") ? py::object(space.attr("dtype")) : py::object(py::none());
  return envs::Space::Box(Eigen::Map<const Vec>(low.data(), low.size()),
                          Eigen::Map<const Vec>(high.data(), high.size()));
}

class PythonEnv final : public envs::Env {
 public:
  PythonEnv(py::object env, const PythonEnvInfo& info)
      : Env(info.spec, info.observation_space, info.action_space),
        env_(std::move(env)),
        action_dtype_(info.action_dtype),
        obs_(Vec::Zero(info.observation_space.dim())) {}
  ~PythonEnv() override {
    py::gil_scoped_acquire gil;
    env_ = py::object();
    action_dtype_ = py::object();
  }

  int state_dim() const override { return 0; }
  Vec GetState() const override { return Vec(); }
  void SetState(const Eigen::Ref<const Vec>& /*state*/) override {
    throw Error(Str(id(), ": a Python env has no settable state"));
  }
  void Observe(Eigen::Ref<Vec> obs) const override { obs = obs_; }

 protected:
  void DoReset(Rng& rng) override {
    py::gil_scoped_acquire gil;
    const uint64_t seed = rng.NextU64() >> 1;  // a non-negative 63-bit seed for numpy
    const py::object result = env_.attr("reset")(py::arg("seed") = seed);
    const py::tuple t = ResultTuple(result, 2, "reset");
    episode_step_ = 0;
    ReadObservation(t[0], "reset()");
  }

  envs::StepResult DoStep(const Eigen::Ref<const Vec>& action) override {
    py::gil_scoped_acquire gil;
    if (++steps_ % kSignalCheckSteps == 0 && PyErr_CheckSignals() != 0) throw py::error_already_set();
    ++episode_step_;
    py::object a;
    if (action_space().is_discrete()) {
      a = py::int_(static_cast<long long>(action[0]));
    } else {
      // a Gaussian policy's action may leave the box: the env gets it clipped to the box, as SB3 gives
      // it, while the rollout keeps the unclipped action for the policy's log-probability
      const envs::Space& space = action_space();
      py::array_t<double> values(action.size());
      double* p = values.mutable_data();
      for (Index i = 0; i < action.size(); ++i) p[i] = std::clamp(action[i], space.low[i], space.high[i]);
      a = action_dtype_.is_none() ? py::object(values) : py::object(values.attr("astype")(action_dtype_));
    }
    const py::tuple t = ResultTuple(env_.attr("step")(a), 5, "step");
    const std::string call = Str("step() at step ", episode_step_, " of the episode");
    ReadObservation(t[0], call.c_str());
    envs::StepResult r;
    r.reward = py::float_(t[1]).cast<double>();
    if (!std::isfinite(r.reward))
      throw Error(Str("the Python env ", id(), ": ", call, " returned the reward ", r.reward,
                      ": rewards must be finite"));
    r.terminated = py::bool_(t[2]).cast<bool>();
    python_truncated_ = py::bool_(t[3]).cast<bool>();
    return r;
  }

  void AfterTimeLimit(envs::StepResult* result) override {
    result->truncated = result->truncated || python_truncated_;
  }

 private:
  py::tuple ResultTuple(const py::object& result, size_t n, const char* call) const {
    if (!py::isinstance<py::tuple>(result) || py::len(result) != n)
      throw Error(Str(id(), ": ", call, "() must return a tuple of ", n, ", got ", Repr(result)));
    return result.cast<py::tuple>();
  }

  // a NaN or inf would reach the policy's observation filter and the oracle, and spoil the run silently
  void ReadObservation(const py::handle& obs, const char* call) {
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obs);
    if (!a || a.size() != obs_.size())
      throw Error(Str("the Python env ", id(), ": ", call, " returned an observation of ", a ? a.size() : 0,
                      " values; the observation space has ", obs_.size()));
    for (Index i = 0; i < obs_.size(); ++i) {
      if (!std::isfinite(a.data()[i]))
        throw Error(Str("the Python env ", id(), ": ", call, " returned an observation whose component ", i,
                        " is ", a.data()[i], ": observations must be finite"));
    }
    std::copy(a.data(), a.data() + a.size(), obs_.data());
  }

  py::object env_;
  py::object action_dtype_;
  Vec obs_;
  bool python_truncated_ = false;
  long long steps_ = 0;
  long long episode_step_ = 0;  // steps since the last reset, for error messages
};

}  // namespace

PythonEnvInfo DescribePythonEnv(const py::handle& env, int horizon) {
  for (const char* attr : {"reset", "step", "observation_space", "action_space"})
    if (!py::hasattr(env, attr))
      throw py::type_error(Str("the env ", Repr(env), " has no '", attr,
                               "': it needs Gymnasium's reset/step/observation_space/action_space"));
  PythonEnvInfo info;
  info.observation_space = SpaceFromPython(env.attr("observation_space"), "observation_space", nullptr);
  if (info.observation_space.is_discrete()) throw Error("observation_space must be a Box, got a Discrete space");
  info.action_space = SpaceFromPython(env.attr("action_space"), "action_space", &info.action_dtype);
  const py::object obs_space = env.attr("observation_space");
  info.float32_observations =
      py::hasattr(obs_space, "dtype") && py::str(obs_space.attr("dtype")).cast<std::string>() == "float32";

  // id and horizon: the spec's, when the env has one (gymnasium.make sets it)
  const py::object spec = py::hasattr(env, "spec") ? py::object(env.attr("spec")) : py::object(py::none());
  std::string id = py::type::of(env).attr("__name__").cast<std::string>();
  int max_steps = 0;
  if (!spec.is_none()) {
    if (py::hasattr(spec, "id") && !spec.attr("id").is_none()) id = spec.attr("id").cast<std::string>();
    if (py::hasattr(spec, "max_episode_steps") && !spec.attr("max_episode_steps").is_none())
      max_steps = spec.attr("max_episode_steps").cast<int>();
  }
  info.spec.id = id;
  info.spec.max_episode_steps = horizon > 0 ? horizon : max_steps;
  if (info.spec.max_episode_steps <= 0)
    throw Error(Str("the env ", id, " has no time limit: pass horizon=H (its spec has no max_episode_steps)"));
  info.spec.reward_threshold = std::nan("");
  info.spec.reference = "Python env " + Repr(py::type::of(env));
  info.spec.float32_observations = info.float32_observations;
  return info;
}

envs::EnvFactory PythonEnvFactory(py::object instance, py::object make, const PythonEnvInfo& info) {
  // the factory is shared by copies of std::function; its Python objects are released with the GIL
  struct Source {
    py::object instance, make;
    ~Source() {
      py::gil_scoped_acquire gil;
      instance = py::object();
      make = py::object();
    }
  };
  auto source = std::shared_ptr<Source>(new Source{std::move(instance), std::move(make)});
  return [source, info]() -> std::unique_ptr<envs::Env> {
    py::gil_scoped_acquire gil;
    py::object env;
    if (!source->make.is_none()) {
      env = source->make();
    } else {
      env = source->instance;  // the probe of the policy search and its one copy (num_envs = 1)
    }
    return std::make_unique<PythonEnv>(std::move(env), info);
  };
}

}  // namespace thor::python
