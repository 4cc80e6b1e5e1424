// Registered tasks and their vectorised copies for Python (Gymnasium's reset/step shapes; the package
// python/thor builds the spaces and the gymnasium.Env classes on top).
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "thor/core/error.h"
#include "thor/core/format.h"
#include "thor/core/rng.h"
#include "thor/envs/registry.h"
#include "thor/envs/vector_env.h"

namespace thor::python {
namespace {

std::string Describe(const py::handle& action) { return py::repr(action).cast<std::string>(); }

// A space as a dict the Python package turns into a Box or Discrete.
py::dict SpaceDict(const envs::Space& space, const char* dtype) {
  py::dict d;
  if (space.is_discrete()) {
    d["type"] = "Discrete";
    d["n"] = space.n;
    d["dtype"] = "int64";
  } else {
    d["type"] = "Box";
    d["low"] = VectorToArray(space.low.data(), space.low.size(), false);
    d["high"] = VectorToArray(space.high.data(), space.high.size(), false);
    d["dtype"] = dtype;
  }
  return d;
}

py::dict InfoDict(const envs::Info& info) {
  py::dict d;
  for (const auto& [key, value] : info) d[py::str(key)] = value;
  return d;
}

// A registered task, stepped one action at a time; one call at a time holds the handle's lock.
class EnvHandle {
 public:
  EnvHandle(const std::string& id, std::optional<int> horizon)
      : env_(envs::MakeEnv(id, envs::EnvOptions{horizon.value_or(0)})),
        obs_(env_->obs_dim()),
        action_(env_->act_dim()),
        float32_(env_->spec().float32_observations) {
    if (horizon.has_value() && *horizon <= 0)
      throw Error(Str(id, ": horizon must be > 0, got ", *horizon));
  }

  py::tuple Reset(std::optional<uint64_t> seed) {
    HandleLock lock(mutex_);
    if (seed.has_value()) {
      env_->Reset(*seed, obs_);
    } else {
      env_->Reset(obs_);
    }
    started_ = true;
    return py::make_tuple(VectorToArray(obs_.data(), obs_.size(), float32_), InfoDict(env_->info()));
  }

  py::tuple Step(const py::handle& action) {
    HandleLock lock(mutex_);
    if (!started_) throw Error(Str(env_->id(), ": call reset() before step()"));
    ActionFromPython(env_->action_space(), env_->id(), action, action_);
    const envs::StepResult r = env_->Step(action_, obs_);
    return py::make_tuple(VectorToArray(obs_.data(), obs_.size(), float32_), r.reward, r.terminated,
                          r.truncated, InfoDict(env_->info()));
  }

  py::array GetState() {
    HandleLock lock(mutex_);
    const Vec s = env_->GetState();
    return VectorToArray(s.data(), s.size(), false);
  }

  void SetState(const py::array_t<double, py::array::c_style | py::array::forcecast>& state) {
    HandleLock lock(mutex_);
    if (state.ndim() != 1 || state.shape(0) != env_->state_dim())
      throw Error(Str(env_->id(), ": set_state needs ", env_->state_dim(), " values, got an array of ",
                      state.size()));
    const Eigen::Map<const Vec> s(state.data(), state.shape(0));
    for (Index i = 0; i < s.size(); ++i)
      if (!std::isfinite(s[i])) throw Error(Str(env_->id(), ": set_state: component ", i, " is not finite"));
    env_->SetState(s);
    env_->Observe(obs_);
  }

  py::array Observe() {
    HandleLock lock(mutex_);
    return VectorToArray(obs_.data(), obs_.size(), float32_);
  }
  const envs::Env& env() const { return *env_; }
  bool float32() const { return float32_; }

 private:
  std::unique_ptr<envs::Env> env_;
  Vec obs_;
  Vec action_;
  bool float32_;
  bool started_ = false;
  // ActionFromPython can run Python code (an action's __index__ or __array__), where another thread may
  // take the GIL and step this env: the lock keeps action_ and obs_ to one call at a time
  std::mutex mutex_;
};

// Copies of a registered task stepped together in C++, with Gymnasium's three autoreset modes. The
// outputs of reset and step live in NumPy buffers allocated once: with copy=false step returns those
// buffers themselves (overwritten by the next step or reset), with copy=true fresh copies of them
// (Gymnasium's `copy`). info is built as SyncVectorEnv's _add_info builds it: each key of a copy's info
// is an array over the copies with a mask `_key`; in same-step mode the copies that ended add
// final_obs (an object array, None for the others), final_info and their masks. The GIL is released
// while stepping when it pays: `release_gil` true or false forces it; unset, it is released when the
// previous step took longer than kReleaseGilAboveNs. One call at a time holds the handle's lock.
class VectorEnvHandle {
 public:
  // Releasing and retaking the GIL costs about 0.1 us (1.5% of the profile of 64 CartPoles, whose step
  // takes 5.8 us); for steps shorter than this another Python thread gains next to nothing from it.
  static constexpr int64_t kReleaseGilAboveNs = 20000;

  VectorEnvHandle(const std::string& id, int num_envs, int threads, std::optional<int> horizon, bool copy,
                  std::optional<bool> release_gil, const std::string& autoreset_mode)
      : copy_(copy), release_gil_(release_gil) {
    if (num_envs < 1 || num_envs > 4096) throw Error(Str("num_envs must be in [1, 4096], got ", num_envs));
    if (threads < 1 || threads > 256) throw Error(Str("threads must be in [1, 256], got ", threads));
    if (horizon.has_value() && *horizon <= 0) throw Error(Str(id, ": horizon must be > 0, got ", *horizon));
    if (autoreset_mode == "NextStep") {
      mode_ = envs::AutoresetMode::kNextStep;
    } else if (autoreset_mode == "SameStep") {
      mode_ = envs::AutoresetMode::kSameStep;
    } else if (autoreset_mode == "Disabled") {
      mode_ = envs::AutoresetMode::kDisabled;
    } else {
      throw Error(Str("autoreset_mode must be NextStep, SameStep or Disabled, got '", autoreset_mode, "'"));
    }
    const envs::EnvOptions options{horizon.value_or(0)};
    envs::MakeEnv(id, options);  // an unknown id throws here, in this thread
    venv_ = std::make_unique<envs::VectorEnv>([id, options] { return envs::MakeEnv(id, options); }, num_envs,
                                              threads);
    venv_->set_autoreset_mode(mode_);
    venv_->set_keep_final_infos(true);  // final_info of same-step mode
    const envs::Env& env = venv_->env(0);
    space_ = env.action_space();
    id_ = env.id();
    float32_ = env.spec().float32_observations;
    actions_.resize(env.act_dim(), num_envs);

    // the output buffers, reused by every step
    const std::vector<py::ssize_t> shape{num_envs, env.obs_dim()};
    obs_ = float32_ ? py::array(py::array_t<float>(shape)) : py::array(py::array_t<double>(shape));
    final_obs_ = float32_ ? py::array(py::array_t<float>(shape)) : py::array(py::array_t<double>(shape));
    rewards_ = py::array_t<double>(num_envs);
    terminated_ = py::array_t<bool>(num_envs);
    truncated_ = py::array_t<bool>(num_envs);
  }

  // seeds: one int or None per copy; mask: None (every copy) or a bool array of the copies to reset
  py::tuple Reset(const py::list& seeds, const py::object& mask) {
    HandleLock lock(mutex_);
    const int n = venv_->num_envs();
    if (static_cast<int>(py::len(seeds)) != n)
      throw Error(Str(id_, ": reset needs one seed per copy (", n, "), got ", py::len(seeds)));
    std::vector<std::optional<uint64_t>> per_copy(n);
    for (int i = 0; i < n; ++i)
      if (!seeds[i].is_none()) per_copy[i] = seeds[i].cast<uint64_t>();
    std::vector<uint8_t> reset(n, 1), empty;
    if (!mask.is_none()) {
      const auto m = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(mask);
      if (!m || m.ndim() != 1 || m.shape(0) != n) throw Error(Str(id_, ": reset_mask must have shape (", n, ",)"));
      for (int i = 0; i < n; ++i) reset[i] = m.data()[i] ? 1 : 0;
      if (!started_ && std::find(reset.begin(), reset.end(), 0) != reset.end())
        throw Error(Str(id_, ": the first reset resets every copy; reset_mask is for later resets"));
    }
    {
      py::gil_scoped_release release;
      venv_->ResetCopies(per_copy, mask.is_none() ? empty : reset);
    }
    started_ = true;
    WriteSamples(venv_->observations(), obs_);
    py::dict info;
    for (int i = 0; i < n; ++i)
      if (reset[i]) AddInfo(info, i, venv_->env(i).info());
    return py::make_tuple(Output(obs_), info);
  }

  py::tuple Step(const py::handle& actions) {
    HandleLock lock(mutex_);
    if (!started_) throw Error(Str(id_, ": call reset() before step()"));
    const int n = venv_->num_envs();
    if (mode_ == envs::AutoresetMode::kDisabled) {
      const std::vector<uint8_t>& ended = venv_->ended();
      for (int i = 0; i < n; ++i)
        if (ended[i])
          throw Error(Str(id_, ": copy ", i, " ended at the last step and autoreset_mode is Disabled: reset it "
                          "with reset(options={'reset_mask': mask}) before the next step"));
    }
    ReadActions(actions);
    released_gil_ = release_gil_.value_or(last_step_ns_ > kReleaseGilAboveNs);
    if (released_gil_) {
      py::gil_scoped_release release;
      TimedStep();
    } else {
      TimedStep();
    }
    // the flags are 0/1 bytes on both sides, so they copy as bytes
    std::memcpy(rewards_.mutable_data(), venv_->rewards().data(), n * sizeof(double));
    static_assert(sizeof(bool) == sizeof(uint8_t));
    std::memcpy(terminated_.mutable_data(), venv_->terminated().data(), n);
    std::memcpy(truncated_.mutable_data(), venv_->truncated().data(), n);
    WriteSamples(venv_->observations(), obs_);
    py::dict info;
    if (mode_ == envs::AutoresetMode::kSameStep && AnyEnded()) AddFinal(info);
    for (int i = 0; i < n; ++i) {
      const envs::Info copy_info = venv_->env(i).info();
      if (!copy_info.empty()) AddInfo(info, i, copy_info);
    }
    return py::make_tuple(Output(obs_), Output(rewards_), Output(terminated_), Output(truncated_), info);
  }

  int num_envs() const { return venv_->num_envs(); }
  const envs::Env& env() const { return venv_->env(0); }
  bool float32() const { return float32_; }
  bool copy() const { return copy_; }
  // whether the last step released the GIL
  bool released_gil() const { return released_gil_; }
  std::vector<bool> ended() const {
    return std::vector<bool>(venv_->ended().begin(), venv_->ended().end());
  }
  py::array time_steps() {
    HandleLock lock(mutex_);
    py::array_t<int64_t> out(venv_->num_envs());
    for (int i = 0; i < venv_->num_envs(); ++i) out.mutable_data()[i] = venv_->time_steps()[i];
    return out;
  }

 private:
  // a buffer as step returns it: itself, or a copy of it with copy=true
  py::object Output(const py::array& buffer) const {
    if (!copy_) return buffer;
    py::array out(buffer.dtype(), std::vector<py::ssize_t>(buffer.shape(), buffer.shape() + buffer.ndim()));
    std::memcpy(out.mutable_data(), buffer.data(), buffer.nbytes());
    return out;
  }

  void TimedStep() {
    const auto start = std::chrono::steady_clock::now();
    venv_->Step(actions_);
    last_step_ns_ = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start).count();
  }

  bool AnyEnded() const {
    const uint8_t* __restrict terminated = venv_->terminated().data();
    const uint8_t* __restrict truncated = venv_->truncated().data();
    uint8_t any = 0;
    for (int i = 0, n = venv_->num_envs(); i < n; ++i) any |= terminated[i] | truncated[i];
    return any != 0;
  }

  // same-step: final_obs as an object array (rows of the final_obs buffer, or copies of them with
  // copy=true; None for copies that go on), final_info as _add_info makes it of each copy's last info
  void AddFinal(py::dict& info) {
    const int n = venv_->num_envs();
    WriteSamples(venv_->final_observations(), final_obs_);
    py::array_t<bool> mask(n);
    py::dict final_info;
    // np.empty(n, object) holds None everywhere; np.array(rows) would stack the rows into 2-D instead
    py::array objects = py::module_::import("numpy").attr("empty")(n, py::dtype("O"));
    const uint8_t* terminated = venv_->terminated().data();
    const uint8_t* truncated = venv_->truncated().data();
    for (int i = 0; i < n; ++i) {
      const bool ended = (terminated[i] | truncated[i]) != 0;
      mask.mutable_data()[i] = ended;
      if (!ended) continue;
      py::object row = final_obs_[py::int_(i)];
      objects[py::int_(i)] = copy_ ? row.attr("copy")() : row;
      AddInfo(final_info, i, venv_->final_info(i));
    }
    info[final_obs_key_] = objects;
    info[final_obs_mask_key_] = mask;
    info[final_info_key_] = final_info;
    info[final_info_mask_key_] = mask.attr("copy")();
  }

  // one copy's info into `vector_info`: key -> float64 array over the copies, `_key` -> its mask
  void AddInfo(py::dict& vector_info, int i, const envs::Info& copy_info) const {
    const int n = venv_->num_envs();
    for (const auto& [key, value] : copy_info) {
      const py::str k(key), mask_key("_" + key);
      if (!vector_info.contains(k)) {
        py::array_t<double> values(n);
        std::fill(values.mutable_data(), values.mutable_data() + n, 0.0);
        py::array_t<bool> mask(n);
        std::fill(mask.mutable_data(), mask.mutable_data() + n, false);
        vector_info[k] = values;
        vector_info[mask_key] = mask;
      }
      vector_info[k].cast<py::array_t<double>>().mutable_data()[i] = value;
      vector_info[mask_key].cast<py::array_t<bool>>().mutable_data()[i] = true;
    }
  }

  // the column-major obs_dim x N samples `m` into the row-major (N, obs_dim) buffer `out`
  void WriteSamples(const Mat& m, py::array& out) const {
    if (float32_) {
      float* __restrict p = static_cast<float*>(out.mutable_data());
      const double* __restrict src = m.data();
      for (Index i = 0, size = m.size(); i < size; ++i) p[i] = static_cast<float>(src[i]);
    } else {
      std::copy(m.data(), m.data() + m.size(), static_cast<double*>(out.mutable_data()));
    }
  }
  // actions: (N,) integers for a Discrete space, (N, act_dim) reals for a Box
  void ReadActions(const py::handle& obj) {
    const int n = venv_->num_envs();
    if (space_.is_discrete()) {
      // fast path: a C-contiguous int64 array of shape (N,), read in place
      if (py::array_t<int64_t, py::array::c_style>::check_(obj)) {
        const auto ints = py::reinterpret_borrow<py::array_t<int64_t, py::array::c_style>>(obj);
        if (ints.ndim() == 1 && ints.shape(0) == n) {
          ReadDiscrete(ints.data());
          return;
        }
      }
    }
    const py::array a = py::array::ensure(obj);
    if (!a) throw py::type_error(Str(id_, ": actions must be an array, got ", Describe(obj)));
    const char kind = a.dtype().kind();
    if (space_.is_discrete()) {
      if (kind != 'i' && kind != 'u')
        throw py::type_error(Str(id_, ": actions of the action space ", space_.ToString(),
                                 " must be integers, got dtype ", py::str(a.dtype()).cast<std::string>()));
      if (a.ndim() != 1 || a.shape(0) != n)
        throw Error(Str(id_, ": actions must have shape (", n, ",), got ", py::str(a.attr("shape")).cast<std::string>()));
      const auto ints = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
      ReadDiscrete(ints.data());
      return;
    }
    if (kind != 'f' && kind != 'i' && kind != 'u')
      throw py::type_error(Str(id_, ": actions must be real numbers, got dtype ", py::str(a.dtype()).cast<std::string>()));
    const int d = static_cast<int>(actions_.rows());
    if (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != d)
      throw Error(Str(id_, ": actions must have shape (", n, ", ", d, "), got ",
                      py::str(a.attr("shape")).cast<std::string>()));
    const auto reals = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    std::copy(reals.data(), reals.data() + actions_.size(), actions_.data());
    if (!actions_.allFinite()) throw Error(Str(id_, ": actions must be finite"));
  }

  void ReadDiscrete(const int64_t* __restrict p) {
    const int n = static_cast<int>(actions_.cols());
    double* __restrict out = actions_.data();
    const int64_t num_actions = space_.n;
    bool in_range = true;
    for (int i = 0; i < n; ++i) {
      in_range &= p[i] >= 0 && p[i] < num_actions;
      out[i] = static_cast<double>(p[i]);
    }
    if (in_range) return;
    for (int i = 0; i < n; ++i)
      if (p[i] < 0 || p[i] >= space_.n)
        throw Error(Str(id_, ": action ", p[i], " of copy ", i, " is not in the action space ", space_.ToString()));
  }

  std::unique_ptr<envs::VectorEnv> venv_;
  envs::AutoresetMode mode_ = envs::AutoresetMode::kNextStep;
  envs::Space space_;
  std::string id_;
  bool float32_ = false;
  bool copy_ = true;
  std::optional<bool> release_gil_;
  bool released_gil_ = false;
  int64_t last_step_ns_ = 0;  // wall time of the last step
  bool started_ = false;
  Mat actions_;
  py::array obs_, final_obs_;
  py::array_t<double> rewards_;
  py::array_t<bool> terminated_, truncated_;
  // made once, not per step
  py::str final_obs_key_{"final_obs"}, final_obs_mask_key_{"_final_obs"};
  py::str final_info_key_{"final_info"}, final_info_mask_key_{"_final_info"};
  std::mutex mutex_;
};

// VectorEnv.step as a plain CPython function (METH_O) bound to a capsule that points at the handle and
// holds a reference to its Python object: without pybind11's dispatcher a call costs about 0.5 us
// less (measured on 64 CartPoles: 9% of the 5.8 us step). Errors become the exceptions pybind11 would raise.
constexpr const char* kStepCapsule = "thor.VectorEnv.step";

PyObject* VectorStepFunction(PyObject* capsule, PyObject* actions) {
  auto* handle = static_cast<VectorEnvHandle*>(PyCapsule_GetPointer(capsule, kStepCapsule));
  if (handle == nullptr) return nullptr;
  try {
    return handle->Step(actions).release().ptr();
  } catch (py::error_already_set& e) {
    e.restore();
  } catch (const py::builtin_exception& e) {
    e.set_error();
  } catch (const Error& e) {
    PyErr_SetString(PyExc_ValueError, e.what());
  } catch (const CheckFailure& e) {
    PyErr_SetString(PyExc_RuntimeError, CheckFailureMessage(e).c_str());
  } catch (const std::exception& e) {
    PyErr_SetString(PyExc_RuntimeError, e.what());
  }
  return nullptr;
}

PyMethodDef kVectorStepDef = {"step", VectorStepFunction, METH_O,
                              "step(actions) -> (obs, rewards, terminated, truncated, info)"};

py::object MakeStepFunction(const py::object& self) {
  auto* handle = self.cast<VectorEnvHandle*>();
  py::capsule capsule(handle, kStepCapsule, [](PyObject* c) { Py_XDECREF(static_cast<PyObject*>(PyCapsule_GetContext(c))); });
  if (PyCapsule_SetContext(capsule.ptr(), self.inc_ref().ptr()) != 0) throw py::error_already_set();
  PyObject* function = PyCFunction_New(&kVectorStepDef, capsule.ptr());
  if (function == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::object>(function);
}

template <class Handle>
py::dict SpecDict(const Handle& h) {
  const envs::Env& env = h.env();
  const envs::EnvSpec& spec = env.spec();
  py::dict d;
  d["id"] = spec.id;
  d["max_episode_steps"] = env.horizon();
  d["reward_threshold"] = std::isnan(spec.reward_threshold) ? py::object(py::none()) : py::float_(spec.reward_threshold);
  d["observation_space"] = SpaceDict(env.observation_space(), ObsDtype(h.float32()));
  d["action_space"] = SpaceDict(env.action_space(), "float32");
  d["state_dim"] = env.state_dim();
  d["state_names"] = env.state_names();
  d["reference"] = spec.reference;
  d["reward_summary"] = spec.reward_summary;
  return d;
}

}  // namespace

void ActionFromPython(const envs::Space& space, const std::string& id, const py::handle& action,
                      Eigen::Ref<Vec> out) {
  if (space.is_discrete()) {
    // Python int or NumPy integer (scalar or one-element array); bool and floats are refused
    py::object value = py::reinterpret_borrow<py::object>(action);
    if (py::isinstance<py::array>(value)) {
      const py::array a = value.cast<py::array>();
      if (a.size() != 1)
        throw Error(Str(id, ": a ", space.ToString(), " action is one integer, got an array of shape ",
                        py::str(a.attr("shape")).cast<std::string>()));
      const char kind = a.dtype().kind();
      if (kind != 'i' && kind != 'u')
        throw py::type_error(Str(id, ": a ", space.ToString(), " action must be an integer, got dtype ",
                                 py::str(a.dtype()).cast<std::string>()));
      value = a.attr("item")();
    } else if (!py::isinstance<py::int_>(value) || py::isinstance<py::bool_>(value)) {
      const py::object numbers = py::module_::import("numbers");
      if (py::isinstance<py::bool_>(value) || !py::isinstance(value, numbers.attr("Integral")))
        throw py::type_error(Str(id, ": a ", space.ToString(), " action must be an integer, got ", Describe(value)));
    }
    const long long a = value.cast<long long>();
    if (a < 0 || a >= space.n)
      throw Error(Str(id, ": action ", a, " is not in the action space ", space.ToString()));
    out[0] = static_cast<double>(a);
    return;
  }
  const py::array arr = py::array::ensure(action);
  if (!arr) throw py::type_error(Str(id, ": a Box action must be an array of numbers, got ", Describe(action)));
  const char kind = arr.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::type_error(Str(id, ": a Box action must hold real numbers, got dtype ",
                             py::str(arr.dtype()).cast<std::string>()));
  if (arr.ndim() != 1 || arr.shape(0) != space.dim())
    throw Error(Str(id, ": action of shape ", py::str(arr.attr("shape")).cast<std::string>(),
                    "; the action space ", space.ToString(), " needs shape (", space.dim(), ",)"));
  const auto reals = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(arr);
  for (Index i = 0; i < out.size(); ++i) {
    out[i] = reals.data()[i];
    if (!std::isfinite(out[i])) throw Error(Str(id, ": action component ", i, " is not finite"));
  }
}

void BindEnvs(py::module_& m) {
  m.def("env_ids", [] { return envs::BuiltinRegistry().Ids(); }, "Ids of the registered tasks.");
  m.def("derive_seed", [](uint64_t parent, uint64_t stream) { return DeriveSeed(parent, stream); },
        py::arg("parent"), py::arg("stream"), "SplitMix64-derived child seed (copy i of a C++ VectorEnv reset with seed s uses derive_seed(s, i); make_vec seeds copy i with s + i, as Gymnasium does).");

  py::class_<EnvHandle>(m, "Env", "A registered task (thor.make wraps it in Gymnasium's API).")
      .def(py::init<const std::string&, std::optional<int>>(), py::arg("id"), py::arg("horizon") = py::none())
      .def("reset", &EnvHandle::Reset, py::arg("seed") = py::none())
      .def("step", &EnvHandle::Step, py::arg("action"))
      .def("get_state", &EnvHandle::GetState)
      .def("set_state", &EnvHandle::SetState, py::arg("state"))
      .def("observe", &EnvHandle::Observe)
      .def_property_readonly("spec", [](const EnvHandle& h) { return SpecDict(h); })
      .def_property_readonly("elapsed_steps", [](const EnvHandle& h) { return h.env().elapsed_steps(); });

  py::class_<VectorEnvHandle>(m, "VectorEnv", "Copies of a registered task stepped together in C++.")
      .def(py::init<const std::string&, int, int, std::optional<int>, bool, std::optional<bool>, const std::string&>(),
           py::arg("id"), py::arg("num_envs"), py::arg("threads") = 1, py::arg("horizon") = py::none(),
           py::arg("copy") = true, py::arg("release_gil") = py::none(), py::arg("autoreset_mode") = "NextStep")
      .def("reset", &VectorEnvHandle::Reset, py::arg("seeds"), py::arg("mask") = py::none(),
           "reset(seeds: one int or None per copy, mask: None or a bool array of the copies to reset)")
      .def("step", &VectorEnvHandle::Step, py::arg("actions"))
      .def_property_readonly("released_gil", &VectorEnvHandle::released_gil)
      .def_property_readonly("step_function", &MakeStepFunction,
                             "step as a function without pybind11's dispatch (what ThorVectorEnv.step is)")
      .def_property_readonly("num_envs", &VectorEnvHandle::num_envs)
      .def_property_readonly("time_steps", &VectorEnvHandle::time_steps)
      .def_property_readonly("ended", [](const VectorEnvHandle& h) { return h.ended(); },
                             "copies whose last step ended them and that were not reset since")
      .def_property_readonly("spec", [](const VectorEnvHandle& h) { return SpecDict(h); });
}

}  // namespace thor::python
