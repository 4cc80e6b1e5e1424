// Oracles and demonstrations for Python: V^e on NumPy batches, the TD fit, demonstrations as dicts of
// NumPy arrays, their HDF5 file and Minari dataset directories; a run's progress.csv as NumPy columns.
#include <pybind11/stl.h>

#include <cmath>
#include <string>

#include "bindings.h"
#include "oracle_handle.h"
#include "thor/algos/oracle_fit.h"
#include "thor/algos/oracle_file.h"
#include "thor/core/error.h"
#include "thor/core/logger.h"
#include "thor/data/demonstrations.h"
#include "thor/data/minari.h"
#include "thor/envs/registry.h"
#include "thor/exp/oracle_pipeline.h"

namespace thor::python {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IntArray = py::array_t<int64_t, py::array::c_style | py::array::forcecast>;

std::string Shape(const py::array& a) { return py::str(a.attr("shape")).cast<std::string>(); }

// values(obs (n, d) or (d,), t (n,) or an int) -> (n,) float64
py::array OracleValues(const OracleHandle& h, const py::object& obs_obj, const py::object& t_obj) {
  const int d = h.oracle().obs_dim();
  const DoubleArray obs = DoubleArray::ensure(obs_obj);
  if (!obs) throw py::type_error("oracle values: obs must be an array of numbers");
  const bool single = obs.ndim() == 1;
  if (!(single && obs.shape(0) == d) && !(obs.ndim() == 2 && obs.shape(1) == d))
    throw Error(Str("oracle values: obs of shape ", Shape(obs), "; the oracle takes (n, ", d, ") or (", d, ",)"));
  const Index n = single ? 1 : obs.shape(0);
  IVec t(n);
  if (py::isinstance<py::int_>(t_obj)) {
    t.setConstant(t_obj.cast<int>());
  } else {
    const IntArray ts = IntArray::ensure(t_obj);
    if (!ts || ts.ndim() != 1 || ts.shape(0) != n)
      throw Error(Str("oracle values: t must be an int or an array of ", n, " step indices"));
    for (Index i = 0; i < n; ++i) t[i] = static_cast<int>(ts.data()[i]);
  }
  const Eigen::Map<const Mat> columns(obs.data(), d, n);  // row-major (n, d) = column-major d x n
  Vec out(n);
  h.oracle().Values(columns, t, out);
  return VectorToArray(out.data(), n, false);
}

py::dict EpisodeToDict(const data::Episode& ep, const data::DemoInfo& info) {
  py::dict d;
  d["id"] = ep.id;
  d["seed"] = ep.seed;
  d["observations"] = SamplesToArray(ep.observations, info.float32_observations);
  const Index T = ep.length();
  if (info.action_n > 0) {
    py::array_t<int64_t> a(T);
    for (Index t = 0; t < T; ++t) a.mutable_data()[t] = std::llround(ep.actions(0, t));
    d["actions"] = a;
  } else {
    d["actions"] = SamplesToArray(ep.actions, false);
  }
  d["rewards"] = VectorToArray(ep.rewards.data(), T, false);
  py::array_t<bool> term(T), trunc(T);
  for (Index t = 0; t < T; ++t) {
    term.mutable_data()[t] = ep.terminations[t] != 0;
    trunc.mutable_data()[t] = ep.truncations[t] != 0;
  }
  d["terminations"] = term;
  d["truncations"] = trunc;
  py::array_t<int64_t> ts(T + 1);
  std::copy(ep.time_steps.begin(), ep.time_steps.end(), ts.mutable_data());
  d["time_steps"] = ts;
  return d;
}

py::dict DemosToDict(const data::Demonstrations& demos) {
  const data::DemoInfo& info = demos.info;
  py::dict d;
  d["env_id"] = info.env_id;
  d["horizon"] = info.horizon;
  d["obs_dim"] = info.obs_dim;
  d["act_dim"] = info.act_dim;
  d["action_n"] = info.action_n;
  d["producer"] = info.producer;
  d["commit"] = info.commit;
  py::list episodes;
  for (const data::Episode& ep : demos.episodes) episodes.append(EpisodeToDict(ep, info));
  d["episodes"] = episodes;
  return d;
}

template <class T>
T Get(const py::dict& d, const char* key, const std::string& where) {
  if (!d.contains(key)) throw Error(Str(where, ": missing key '", key, "'"));
  try {
    return d[key].cast<T>();
  } catch (const py::cast_error&) {
    throw py::type_error(Str(where, ": key '", key, "' has the wrong type: ", py::repr(d[key]).cast<std::string>()));
  }
}

// A (rows, cols) or (rows,) array as the column-major cols x rows matrix (one sample per column).
Mat ArrayToSamples(const py::handle& obj, Index cols_if_1d, const std::string& where) {
  const DoubleArray a = DoubleArray::ensure(obj);
  if (!a) throw py::type_error(Str(where, " must be an array of numbers"));
  if (a.ndim() == 1 && cols_if_1d == 1) return Eigen::Map<const Mat>(a.data(), 1, a.shape(0));
  if (a.ndim() != 2) throw Error(Str(where, " must be two-dimensional, got shape ", Shape(a)));
  return Eigen::Map<const Mat>(a.data(), a.shape(1), a.shape(0));
}

std::vector<uint8_t> Flags(const py::handle& obj, const std::string& where) {
  const py::array a = py::array::ensure(obj);
  if (!a || a.ndim() != 1) throw Error(Str(where, " must be a one-dimensional array"));
  const auto ints = IntArray::ensure(a.attr("astype")("int64"));
  std::vector<uint8_t> out(a.shape(0));
  for (size_t i = 0; i < out.size(); ++i) out[i] = ints.data()[i] != 0;
  return out;
}

// The dict of DemosToDict back: env_id and horizon required; the dimensions default to the first
// episode's arrays; integer actions need action_n; time_steps default to 0..T, ids to the index.
data::Demonstrations DemosFromDict(const py::dict& d) {
  data::Demonstrations demos;
  data::DemoInfo& info = demos.info;
  info.env_id = Get<std::string>(d, "env_id", "demonstrations");
  info.horizon = Get<int>(d, "horizon", "demonstrations");
  const py::list episodes = Get<py::list>(d, "episodes", "demonstrations");
  if (episodes.size() == 0) throw Error("demonstrations: no episodes");
  const py::dict first = episodes[0].cast<py::dict>();
  const py::array first_obs = py::array::ensure(first["observations"]);
  const py::array first_act = py::array::ensure(first["actions"]);
  if (!first_obs || !first_act) throw py::type_error("demonstrations: observations and actions must be arrays");
  info.obs_dim = d.contains("obs_dim") ? d["obs_dim"].cast<int>() : (first_obs.ndim() == 2 ? int(first_obs.shape(1)) : 1);
  info.act_dim = d.contains("act_dim") ? d["act_dim"].cast<int>() : (first_act.ndim() == 2 ? int(first_act.shape(1)) : 1);
  info.action_n = d.contains("action_n") ? d["action_n"].cast<int>() : 0;
  const char kind = first_act.dtype().kind();
  if (info.action_n == 0 && (kind == 'i' || kind == 'u'))
    throw Error("demonstrations: integer actions need action_n (the number of discrete actions)");
  if (d.contains("producer")) info.producer = d["producer"].cast<std::string>();
  if (d.contains("commit")) info.commit = d["commit"].cast<std::string>();
  for (size_t e = 0; e < episodes.size(); ++e) {
    const std::string where = Str("demonstrations episode ", e);
    const py::dict ed = episodes[e].cast<py::dict>();
    data::Episode ep;
    ep.id = ed.contains("id") ? ed["id"].cast<int64_t>() : static_cast<int64_t>(e);
    ep.seed = ed.contains("seed") ? ed["seed"].cast<int64_t>() : -1;
    ep.observations = ArrayToSamples(Get<py::object>(ed, "observations", where), info.obs_dim, where + " observations");
    ep.actions = ArrayToSamples(Get<py::object>(ed, "actions", where), info.act_dim, where + " actions");
    const DoubleArray rewards = DoubleArray::ensure(Get<py::object>(ed, "rewards", where));
    if (!rewards || rewards.ndim() != 1) throw Error(where + " rewards must be a one-dimensional array");
    ep.rewards = Eigen::Map<const Vec>(rewards.data(), rewards.shape(0));
    ep.terminations = Flags(Get<py::object>(ed, "terminations", where), where + " terminations");
    ep.truncations = Flags(Get<py::object>(ed, "truncations", where), where + " truncations");
    if (ed.contains("time_steps")) {
      const IntArray ts = IntArray::ensure(ed["time_steps"]);
      if (!ts || ts.ndim() != 1) throw Error(where + " time_steps must be a one-dimensional array");
      ep.time_steps.assign(ts.data(), ts.data() + ts.shape(0));
    } else {
      for (Index t = 0; t <= ep.rewards.size(); ++t) ep.time_steps.push_back(t);
    }
    demos.episodes.push_back(std::move(ep));
  }
  demos.Validate("demonstrations");
  return demos;
}

// Minari spaces: a registered task's own, else from Python space objects (low/high/dtype), else
// unbounded float64.
data::MinariDatasetSpec MinariSpec(const data::Demonstrations& demos, const std::string& dataset_id,
                                   const py::object& observation_space, const py::object& action_space) {
  if (envs::BuiltinRegistry().Contains(demos.info.env_id) && observation_space.is_none() && action_space.is_none()) {
    const std::unique_ptr<envs::Env> env = envs::MakeEnv(demos.info.env_id);
    return exp::MinariSpecForEnv(*env, dataset_id);
  }
  data::MinariDatasetSpec spec;
  spec.dataset_id = dataset_id;
  spec.entry_point = "";
  auto box = [](const py::object& space, data::MinariBox* out) {
    if (space.is_none() || py::hasattr(space, "n")) return;
    const DoubleArray low = DoubleArray::ensure(space.attr("low")), high = DoubleArray::ensure(space.attr("high"));
    out->low = Eigen::Map<const Vec>(low.data(), low.size());
    out->high = Eigen::Map<const Vec>(high.data(), high.size());
    out->dtype = py::str(space.attr("dtype")).cast<std::string>();
  };
  box(observation_space, &spec.observation_space);
  box(action_space, &spec.action_space);
  spec.env_spec_id = demos.info.env_id;
  return spec;
}

}  // namespace

void BindData(py::module_& m) {
  py::class_<OracleHandle>(m, "Oracle", "V^e(s, t), the expert's reward-to-go (a network oracle).")
      .def("values", &OracleValues, py::arg("obs"), py::arg("t"),
           "V^e of raw observations (n, obs_dim) at step indices t (n,) or one int; returns (n,) float64.")
      .def_property_readonly("obs_dim", [](const OracleHandle& h) { return h.oracle().obs_dim(); })
      .def_property_readonly("env_id", [](const OracleHandle& h) { return h.env_id; })
      .def_property_readonly("discount", [](const OracleHandle& h) { return h.discount; })
      .def_property_readonly("horizon", [](const OracleHandle& h) { return h.mlp.horizon(); })
      .def_property_readonly("time_input", [](const OracleHandle& h) { return h.mlp.time_input(); })
      .def_property_readonly("meta", [](const OracleHandle& h) { return FromJson(h.meta); })
      .def("save", [](const OracleHandle& h, const std::string& path) {
        algos::SaveOracle(path, h.mlp, h.env_id, h.discount, h.meta);
      }, py::arg("path"), "Writes the oracle file `thor train --oracle` reads.");

  m.def("load_oracle", [](const std::string& path) {
    algos::OracleFile file = algos::ReadOracleFile(path);
    return OracleHandle{std::move(file.oracle), file.env_id, file.discount, file.meta,
                        Str("thor.load_oracle('", path, "')"), file.checksum};
  }, py::arg("path"));

  m.def("fit_oracle", [](const py::dict& demos_dict, const py::dict& settings) {
    const data::Demonstrations demos = DemosFromDict(demos_dict);
    Json j = ToJson(settings);
    // the task's default oracle form unless the caller chose one
    if (!j.contains("time_input")) j["time_input"] = algos::DefaultTimeInput(demos.info.env_id);
    const algos::OracleFitConfig config = algos::OracleFitConfig::FromJson(j, "thor.fit_oracle");
    algos::OracleFitResult r;
    {
      py::gil_scoped_release release;
      r = algos::FitOracle(demos, config);
    }
    Json meta{{"fit_config", config.ToJson()}, {"fit", r.ToJson()}};
    return py::make_tuple(OracleHandle{r.oracle, demos.info.env_id, config.discount, meta,
                                       Str("thor.fit_oracle on ", demos.info.env_id), /*checksum=*/""},
                          FromJson(r.ToJson()));
  }, py::arg("demos"), py::arg("settings"));

  m.def("read_progress", [](const std::string& path) {
    const CsvTable table = ReadCsvTable(path);
    py::dict out;
    for (size_t c = 0; c < table.header.size(); ++c)
      out[py::str(table.header[c])] =
          VectorToArray(table.columns[c].data(), Index(table.columns[c].size()), /*float32=*/false);
    return out;
  }, py::arg("path"), "A progress.csv as {column: float64 array}, in the file's column order.");
  m.def("load_demos", [](const std::string& path) { return DemosToDict(data::ReadDemonstrations(path)); },
        py::arg("path"), "A demonstrations file or a Minari dataset directory, as a dict of NumPy arrays.");
  m.def("save_demos", [](const std::string& path, const py::dict& demos) {
    data::SaveDemonstrations(path, DemosFromDict(demos));
  }, py::arg("path"), py::arg("demos"));
  m.def("save_minari", [](const std::string& root, const std::string& dataset_id, const py::dict& demos_dict,
                          const py::object& observation_space, const py::object& action_space) {
    const data::Demonstrations demos = DemosFromDict(demos_dict);
    data::SaveMinariDataset(root, demos, MinariSpec(demos, dataset_id, observation_space, action_space));
    return data::MinariDataPath(root, dataset_id);
  }, py::arg("root"), py::arg("dataset_id"), py::arg("demos"), py::arg("observation_space") = py::none(),
        py::arg("action_space") = py::none());
}

}  // namespace thor::python
