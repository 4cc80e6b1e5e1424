#include "thor/data/demonstrations.h"

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <utility>

#include "thor/core/check.h"
#include "thor/core/error.h"
#include "thor/core/json_config.h"

namespace thor::data {
namespace {

constexpr const char* kFormatName = "thor-demonstrations";
constexpr const char* kEpisodePrefix = "episode_";
// fixed-length string attributes longer than this are refused as corrupt (the producer's config,
// the longest, is a few kB)
constexpr size_t kMaxStringAttribute = size_t(1) << 24;
// a dataset may hold more bytes than the file stores for it by this factor (gzip reaches about
// 1000 on constant data), or by up to kMinUnstoredBytes of fill values
constexpr uint64_t kMaxExpansion = 4096;
constexpr uint64_t kMinUnstoredBytes = uint64_t(1) << 20;

// Owns an HDF5 identifier and closes it with the matching H5*close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : id_(other.id_), closer_(other.closer_) { other.id_ = -1; }
  Handle& operator=(Handle&& other) noexcept {
    std::swap(id_, other.id_);
    std::swap(closer_, other.closer_);
    return *this;
  }
  ~Handle() {
    if (id_ >= 0 && closer_ != nullptr) closer_(id_);
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

// Silences HDF5's automatic error printing for the lifetime of the guard (errors are reported as
// thor::Error with the library's message instead).
class QuietHdf5 {
 public:
  QuietHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// The innermost message of HDF5's current error stack ("" if empty), e.g. "truncated file: ...".
std::string Hdf5Reason() {
  std::string reason;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* err, void* out) -> herr_t {
        if (n == 0 && err->desc != nullptr) *static_cast<std::string*>(out) = err->desc;
        return 0;
      },
      &reason);
  return reason.empty() ? std::string() : " (" + reason + ")";
}

// ---------------------------------------------------------------------------------------------
// writing

class Writer {
 public:
  explicit Writer(std::string path) : path_(std::move(path)) {}

  void Fail(const std::string& what) const {
    throw Error(Str("cannot write demonstrations '", path_, "': ", what, Hdf5Reason()));
  }
  void Check(herr_t status, const std::string& what) const {
    if (status < 0) Fail(what);
  }
  Handle CheckId(hid_t id, Handle::Closer closer, const std::string& what) const {
    if (id < 0) Fail(what);
    return Handle(id, closer);
  }

  void IntAttribute(hid_t loc, const char* name, int64_t value) const {
    Handle space = CheckId(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
    Handle attr = CheckId(H5Acreate2(loc, name, H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                          H5Aclose, Str("attribute ", name));
    Check(H5Awrite(attr.get(), H5T_NATIVE_INT64, &value), Str("attribute ", name));
  }

  // Variable-length UTF-8 string, as h5py writes a Python str.
  void StringAttribute(hid_t loc, const char* name, const std::string& value) const {
    Handle type = CheckId(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
    Check(H5Tset_size(type.get(), H5T_VARIABLE), "string type");
    Check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "string type");
    Handle space = CheckId(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
    Handle attr = CheckId(H5Acreate2(loc, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                          H5Aclose, Str("attribute ", name));
    const char* text = value.c_str();
    Check(H5Awrite(attr.get(), type.get(), &text), Str("attribute ", name));
  }

  void Dataset(hid_t loc, const std::string& where, const char* name, int rank, const hsize_t* dims,
               hid_t file_type, hid_t mem_type, const void* data) const {
    Handle space = CheckId(H5Screate_simple(rank, dims, nullptr), H5Sclose, Str(where, "/", name));
    Handle set = CheckId(H5Dcreate2(loc, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                                    H5P_DEFAULT),
                         H5Dclose, Str(where, "/", name));
    Check(H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), Str(where, "/", name));
  }

 private:
  std::string path_;
};

// h5py's bool: an enum over int8 with FALSE = 0 and TRUE = 1.
Handle BoolType() {
  Handle type(H5Tenum_create(H5T_NATIVE_INT8), H5Tclose);
  THOR_CHECK(type.ok());
  int8_t value = 0;
  H5Tenum_insert(type.get(), "FALSE", &value);
  value = 1;
  H5Tenum_insert(type.get(), "TRUE", &value);
  return type;
}

void WriteFile(const std::string& tmp, const Demonstrations& demos) {
  const Writer w(tmp);
  Handle file = w.CheckId(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                          "cannot create the file");
  const DemoInfo& info = demos.info;
  w.StringAttribute(file.get(), "format", kFormatName);
  w.IntAttribute(file.get(), "format_version", kDemoFormatVersion);
  w.StringAttribute(file.get(), "env_id", info.env_id);
  w.IntAttribute(file.get(), "horizon", info.horizon);
  w.IntAttribute(file.get(), "obs_dim", info.obs_dim);
  w.IntAttribute(file.get(), "act_dim", info.act_dim);
  w.IntAttribute(file.get(), "action_n", info.action_n);
  w.IntAttribute(file.get(), "total_steps", demos.total_steps());
  w.IntAttribute(file.get(), "total_episodes", static_cast<int64_t>(demos.episodes.size()));
  w.StringAttribute(file.get(), "producer", info.producer);
  w.StringAttribute(file.get(), "commit", info.commit);

  const Handle bool_type = BoolType();
  for (const Episode& ep : demos.episodes) {
    const std::string name = Str(kEpisodePrefix, ep.id);
    Handle group = w.CheckId(H5Gcreate2(file.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT,
                                        H5P_DEFAULT),
                             H5Gclose, name);
    const hsize_t steps = static_cast<hsize_t>(ep.length());
    w.IntAttribute(group.get(), "id", ep.id);
    w.IntAttribute(group.get(), "total_steps", ep.length());
    w.IntAttribute(group.get(), "seed", ep.seed);

    // column-major obs_dim x (T+1) is the row-major (T+1, obs_dim) layout of the dataset
    const hsize_t obs_dims[2] = {steps + 1, static_cast<hsize_t>(info.obs_dim)};
    w.Dataset(group.get(), name, "observations", 2, obs_dims,
              info.float32_observations ? H5T_IEEE_F32LE : H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
              ep.observations.data());
    if (info.action_n > 0) {
      std::vector<int64_t> actions(steps);
      for (hsize_t t = 0; t < steps; ++t) actions[t] = std::llround(ep.actions(0, t));
      w.Dataset(group.get(), name, "actions", 1, &steps, H5T_STD_I64LE, H5T_NATIVE_INT64,
                actions.data());
    } else {
      const hsize_t act_dims[2] = {steps, static_cast<hsize_t>(info.act_dim)};
      w.Dataset(group.get(), name, "actions", 2, act_dims, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                ep.actions.data());
    }
    w.Dataset(group.get(), name, "rewards", 1, &steps, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
              ep.rewards.data());
    w.Dataset(group.get(), name, "terminations", 1, &steps, bool_type.get(), bool_type.get(),
              ep.terminations.data());
    w.Dataset(group.get(), name, "truncations", 1, &steps, bool_type.get(), bool_type.get(),
              ep.truncations.data());
    const hsize_t time_dims = steps + 1;
    w.Dataset(group.get(), name, "time_steps", 1, &time_dims, H5T_STD_I64LE, H5T_NATIVE_INT64,
              ep.time_steps.data());
  }
  w.Check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "flush");
}

// ---------------------------------------------------------------------------------------------
// reading

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& where, const std::string& what) const {
    throw Error(Str("demonstrations '", path_, "': ", where.empty() ? "" : where + ": ", what));
  }

  bool Exists(hid_t loc, const std::string& name) const {
    return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0;
  }

  // The type of an opened attribute that holds one value (a scalar or a 1-element array): reading
  // a larger dataspace into one value would overrun it.
  Handle OpenSingle(const Handle& attr, const std::string& where, const char* name) const {
    Handle type(attr.ok() ? H5Aget_type(attr.get()) : -1, H5Tclose);
    Handle space(attr.ok() ? H5Aget_space(attr.get()) : -1, H5Sclose);
    if (!type.ok() || !space.ok()) Fail(where, Str("cannot open attribute '", name, "'", Hdf5Reason()));
    const hssize_t points = H5Sget_simple_extent_npoints(space.get());
    if (points != 1)
      Fail(where, Str("attribute '", name, "' must hold one value, not ", points < 0 ? 0 : points));
    return type;
  }

  int64_t IntAttribute(hid_t loc, const std::string& where, const char* name) const {
    if (H5Aexists(loc, name) <= 0) Fail(where, Str("missing attribute '", name, "'"));
    Handle attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
    Handle type = OpenSingle(attr, where, name);
    if (H5Tget_class(type.get()) != H5T_INTEGER)
      Fail(where, Str("attribute '", name, "' must be an integer"));
    int64_t value = 0;
    if (H5Aread(attr.get(), H5T_NATIVE_INT64, &value) < 0)
      Fail(where, Str("cannot read attribute '", name, "'", Hdf5Reason()));
    return value;
  }

  int64_t IntAttributeOr(hid_t loc, const std::string& where, const char* name,
                         int64_t fallback) const {
    return H5Aexists(loc, name) > 0 ? IntAttribute(loc, where, name) : fallback;
  }

  std::string StringAttribute(hid_t loc, const std::string& where, const char* name) const {
    if (H5Aexists(loc, name) <= 0) Fail(where, Str("missing attribute '", name, "'"));
    Handle attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
    Handle type = OpenSingle(attr, where, name);
    if (H5Tget_class(type.get()) != H5T_STRING)
      Fail(where, Str("attribute '", name, "' must be a string"));
    std::string value;
    if (H5Tis_variable_str(type.get()) > 0) {
      Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
      H5Tset_size(mem.get(), H5T_VARIABLE);
      H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
      char* text = nullptr;
      if (H5Aread(attr.get(), mem.get(), &text) < 0)
        Fail(where, Str("cannot read attribute '", name, "'", Hdf5Reason()));
      if (text != nullptr) {
        value = text;
        H5free_memory(text);
      }
    } else {
      const size_t size = H5Tget_size(type.get());
      if (size == 0 || size > kMaxStringAttribute)
        Fail(where, Str("attribute '", name, "' has an implausible size of ", size, " bytes"));
      std::vector<char> buffer(size + 1, '\0');
      if (H5Aread(attr.get(), type.get(), buffer.data()) < 0)
        Fail(where, Str("cannot read attribute '", name, "'", Hdf5Reason()));
      value = buffer.data();
    }
    // the strings end up in JSON (reports, the oracle file), which must be UTF-8
    if (!IsValidUtf8(value)) Fail(where, Str("attribute '", name, "' is not valid UTF-8 text"));
    return value;
  }

  // An opened dataset with its shape and type class.
  struct Data {
    Handle set;
    Handle type;
    std::vector<hsize_t> dims;
    H5T_class_t type_class = H5T_NO_CLASS;
    std::string where;  // "episode_3/observations"
  };

  Data Open(hid_t group, const std::string& group_name, const char* name) const {
    Data data;
    data.where = group_name + "/" + name;
    if (!Exists(group, name)) Fail(data.where, "missing dataset");
    data.set = Handle(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
    if (!data.set.ok()) Fail(data.where, Str("cannot open dataset", Hdf5Reason()));
    data.type = Handle(H5Dget_type(data.set.get()), H5Tclose);
    Handle space(H5Dget_space(data.set.get()), H5Sclose);
    if (!data.type.ok() || !space.ok()) Fail(data.where, Str("cannot read dataset", Hdf5Reason()));
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 0) Fail(data.where, "cannot read the dataset's shape");
    data.dims.resize(rank);
    H5Sget_simple_extent_dims(space.get(), data.dims.data(), nullptr);
    data.type_class = H5Tget_class(data.type.get());
    // a corrupt or hostile extent (e.g. 2^40 rows, never written, read back as fill values) must
    // not make the reader allocate it: the data read (as 8-byte numbers) may exceed what the file
    // stores only by what compression can explain
    uint64_t points = 1;
    for (hsize_t d : data.dims)
      if (__builtin_mul_overflow(points, uint64_t(d), &points)) points = UINT64_MAX;
    const uint64_t stored = H5Dget_storage_size(data.set.get());
    const uint64_t allowed = std::max<uint64_t>(kMinUnstoredBytes, stored > UINT64_MAX / kMaxExpansion
                                                                       ? UINT64_MAX
                                                                       : stored * kMaxExpansion);
    if (points > allowed / 8)
      Fail(data.where, Str("declares ", points, " values in shape ", Shape(data.dims), " but the file stores ",
                           stored, " bytes of them (corrupt extent?)"));
    return data;
  }

  static std::string Shape(const std::vector<hsize_t>& dims) {
    std::string s = "(";
    for (size_t i = 0; i < dims.size(); ++i) s += Str(i ? ", " : "", dims[i]);
    return s + (dims.size() == 1 ? ",)" : ")");
  }

  // Requires the shape (rows) or (rows, cols); cols < 0 means rank 1. `also_rank1` accepts (rows,)
  // for cols == 1.
  void RequireShape(const Data& data, hsize_t rows, int cols, bool also_rank1,
                    const std::string& why) const {
    const bool rank1_ok = data.dims.size() == 1 && data.dims[0] == rows && (cols < 0 || also_rank1);
    const bool rank2_ok = cols >= 0 && data.dims.size() == 2 && data.dims[0] == rows &&
                          data.dims[1] == static_cast<hsize_t>(cols);
    if (rank1_ok || rank2_ok) return;
    const std::string expected = cols < 0 ? Shape({rows}) : Shape({rows, static_cast<hsize_t>(cols)});
    Fail(data.where, Str("has shape ", Shape(data.dims), ", expected ", expected, " (", why, ")"));
  }

  void Read(const Data& data, hid_t mem_type, void* out) const {
    if (H5Dread(data.set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
      Fail(data.where, Str("cannot read the data; the file may be truncated or corrupt", Hdf5Reason()));
  }

  void ReadFloat(const Data& data, double* out) const {
    if (data.type_class != H5T_FLOAT && data.type_class != H5T_INTEGER)
      Fail(data.where, "must hold numbers (float or integer)");
    Read(data, H5T_NATIVE_DOUBLE, out);
  }

  // Booleans: h5py's enum bool or any integer type holding 0/1.
  std::vector<uint8_t> ReadFlags(const Data& data) const {
    const size_t n = data.dims.empty() ? 0 : data.dims[0];
    std::vector<uint8_t> flags(n);
    if (data.type_class == H5T_ENUM) {
      Handle mem(H5Tget_native_type(data.type.get(), H5T_DIR_ASCEND), H5Tclose);
      if (!mem.ok() || H5Tget_size(mem.get()) != 1)
        Fail(data.where, "must be bool (an 8-bit enum) or integer 0/1");
      std::vector<int8_t> raw(n);
      Read(data, mem.get(), raw.data());
      for (size_t i = 0; i < n; ++i) {
        if (raw[i] != 0 && raw[i] != 1)
          Fail(data.where, Str("entry ", i, " is ", int(raw[i]), ", expected 0 or 1"));
        flags[i] = static_cast<uint8_t>(raw[i]);
      }
    } else if (data.type_class == H5T_INTEGER) {
      std::vector<int64_t> raw(n);
      Read(data, H5T_NATIVE_INT64, raw.data());
      for (size_t i = 0; i < n; ++i) {
        if (raw[i] != 0 && raw[i] != 1)
          Fail(data.where, Str("entry ", i, " is ", raw[i], ", expected 0 or 1"));
        flags[i] = static_cast<uint8_t>(raw[i]);
      }
    } else {
      Fail(data.where, "must be bool or integer 0/1");
    }
    return flags;
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Names of the episode groups of the file, sorted by id; throws on a malformed name.
std::vector<std::pair<int64_t, std::string>> EpisodeNames(const Reader& r, hid_t file) {
  std::vector<std::string> names;
  const herr_t status = H5Literate(
      file, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
        static_cast<std::vector<std::string>*>(out)->push_back(name);
        return 0;
      },
      &names);
  if (status < 0) r.Fail("", Str("cannot list the groups; the file may be corrupt", Hdf5Reason()));
  std::vector<std::pair<int64_t, std::string>> episodes;
  const size_t prefix = std::strlen(kEpisodePrefix);
  for (const std::string& name : names) {
    if (name.rfind(kEpisodePrefix, 0) != 0) continue;
    const std::string digits = name.substr(prefix);
    if (digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit) ||
        digits.size() > 18)
      r.Fail(name, "episode group names must be 'episode_<id>' with a non-negative integer id");
    episodes.emplace_back(std::stoll(digits), name);
  }
  std::sort(episodes.begin(), episodes.end());
  return episodes;
}

Episode ReadEpisode(const Reader& r, hid_t file, const DemoInfo& info, int64_t id,
                    const std::string& name) {
  Handle group(H5Gopen2(file, name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!group.ok()) r.Fail(name, Str("is not a group", Hdf5Reason()));
  Episode ep;
  ep.id = id;
  ep.seed = r.IntAttributeOr(group.get(), name, "seed", -1);

  // the rewards fix T; every other dataset is checked against it
  const Reader::Data rewards = r.Open(group.get(), name, "rewards");
  if (rewards.dims.size() != 1 || rewards.dims[0] == 0)
    r.Fail(rewards.where, Str("has shape ", Reader::Shape(rewards.dims), ", expected (T,) with T >= 1"));
  const hsize_t steps = rewards.dims[0];
  ep.rewards.resize(static_cast<Index>(steps));
  r.ReadFloat(rewards, ep.rewards.data());

  const Reader::Data obs = r.Open(group.get(), name, "observations");
  r.RequireShape(obs, steps + 1, info.obs_dim, /*also_rank1=*/info.obs_dim == 1,
                 Str("T+1 = ", steps + 1, " rows for T = ", steps, " rewards; obs_dim = ", info.obs_dim));
  ep.observations.resize(info.obs_dim, static_cast<Index>(steps + 1));
  r.ReadFloat(obs, ep.observations.data());

  const Reader::Data actions = r.Open(group.get(), name, "actions");
  r.RequireShape(actions, steps, info.act_dim, /*also_rank1=*/info.act_dim == 1,
                 Str("T = ", steps, " rows; act_dim = ", info.act_dim));
  ep.actions.resize(info.act_dim, static_cast<Index>(steps));
  if (info.action_n > 0 && actions.type_class != H5T_INTEGER)
    r.Fail(actions.where, Str("must hold integers for a discrete action space (action_n = ",
                              info.action_n, ")"));
  r.ReadFloat(actions, ep.actions.data());

  const Reader::Data terminations = r.Open(group.get(), name, "terminations");
  r.RequireShape(terminations, steps, /*cols=*/-1, false, Str("T = ", steps));
  ep.terminations = r.ReadFlags(terminations);
  const Reader::Data truncations = r.Open(group.get(), name, "truncations");
  r.RequireShape(truncations, steps, /*cols=*/-1, false, Str("T = ", steps));
  ep.truncations = r.ReadFlags(truncations);

  ep.time_steps.resize(steps + 1);
  if (r.Exists(group.get(), "time_steps")) {
    const Reader::Data time_steps = r.Open(group.get(), name, "time_steps");
    r.RequireShape(time_steps, steps + 1, /*cols=*/-1, false, Str("T+1 = ", steps + 1));
    if (time_steps.type_class != H5T_INTEGER) r.Fail(time_steps.where, "must hold integers");
    r.Read(time_steps, H5T_NATIVE_INT64, ep.time_steps.data());
  } else {
    for (hsize_t j = 0; j <= steps; ++j) ep.time_steps[j] = static_cast<int64_t>(j);
  }

  if (H5Aexists(group.get(), "total_steps") > 0) {
    const int64_t stated = r.IntAttribute(group.get(), name, "total_steps");
    if (stated != static_cast<int64_t>(steps))
      r.Fail(name, Str("attribute total_steps is ", stated, " but the datasets hold ", steps, " steps"));
  }
  return ep;
}

}  // namespace

bool Episode::Finished(int horizon) const {
  if (length() == 0) return true;
  return terminations.back() != 0 || time_steps.back() >= horizon;
}

int64_t Demonstrations::total_steps() const {
  int64_t total = 0;
  for (const Episode& ep : episodes) total += ep.length();
  return total;
}

void Demonstrations::Validate(const std::string& where) const {
  const auto fail = [&](const std::string& what) {
    throw Error(Str("demonstrations '", where, "': ", what));
  };
  if (info.env_id.empty()) fail("env_id is empty");
  if (info.horizon < 1) fail(Str("horizon must be >= 1, got ", info.horizon));
  if (info.obs_dim < 1) fail(Str("obs_dim must be >= 1, got ", info.obs_dim));
  if (info.act_dim < 1) fail(Str("act_dim must be >= 1, got ", info.act_dim));
  if (info.action_n < 0) fail(Str("action_n must be >= 0, got ", info.action_n));
  if (info.action_n > 0 && info.act_dim != 1)
    fail(Str("a discrete action space has act_dim 1, got ", info.act_dim));
  std::vector<int64_t> ids;
  for (const Episode& ep : episodes) {
    const std::string name = Str(kEpisodePrefix, ep.id);
    const auto bad = [&](const std::string& what) { fail(name + ": " + what); };
    if (ep.id < 0) bad("the id must be >= 0");
    ids.push_back(ep.id);
    const Index steps = ep.rewards.size();
    if (steps < 1) bad("rewards: an episode needs at least one step");
    if (ep.observations.rows() != info.obs_dim || ep.observations.cols() != steps + 1)
      bad(Str("observations: shape (", ep.observations.cols(), ", ", ep.observations.rows(),
              "), expected (", steps + 1, ", ", info.obs_dim, ") (T+1 rows, obs_dim columns)"));
    if (ep.actions.rows() != info.act_dim || ep.actions.cols() != steps)
      bad(Str("actions: shape (", ep.actions.cols(), ", ", ep.actions.rows(), "), expected (", steps,
              ", ", info.act_dim, ")"));
    if (static_cast<Index>(ep.terminations.size()) != steps)
      bad(Str("terminations: ", ep.terminations.size(), " entries, expected T = ", steps));
    if (static_cast<Index>(ep.truncations.size()) != steps)
      bad(Str("truncations: ", ep.truncations.size(), " entries, expected T = ", steps));
    if (static_cast<Index>(ep.time_steps.size()) != steps + 1)
      bad(Str("time_steps: ", ep.time_steps.size(), " entries, expected T+1 = ", steps + 1));
    if (!ep.observations.allFinite()) bad("observations: non-finite value");
    if (!ep.actions.allFinite()) bad("actions: non-finite value");
    if (!ep.rewards.allFinite()) bad("rewards: non-finite value");
    for (Index t = 0; t < steps; ++t) {
      // an episode ends at its first terminated or truncated step
      if (t + 1 < steps && (ep.terminations[t] || ep.truncations[t]))
        bad(Str("terminations/truncations: step ", t, " ends the episode but ", steps - t - 1,
                " steps follow"));
      if (info.action_n > 0) {
        const double a = ep.actions(0, t);
        if (a != std::floor(a) || a < 0 || a >= info.action_n)
          bad(Str("actions: step ", t, " has action ", a, ", expected an integer in [0, ",
                  info.action_n, ")"));
      }
    }
    if (ep.time_steps[0] < 0) bad(Str("time_steps: starts at ", ep.time_steps[0], " < 0"));
    // checked before the steps, so that time_steps[j - 1] + 1 below cannot overflow
    if (ep.time_steps[0] > info.horizon)
      bad(Str("time_steps: starts at ", ep.time_steps[0], " beyond the horizon ", info.horizon));
    for (Index j = 1; j <= steps; ++j)
      if (ep.time_steps[j] != ep.time_steps[j - 1] + 1)
        bad(Str("time_steps: entry ", j, " is ", ep.time_steps[j], " after ", ep.time_steps[j - 1],
                ", expected consecutive step indices"));
    if (ep.time_steps[steps] > info.horizon)
      bad(Str("time_steps: ends at ", ep.time_steps[steps], " beyond the horizon ", info.horizon));
  }
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end()) fail("two episodes share an id");
}

void SaveDemonstrations(const std::string& path, const Demonstrations& demos) {
  demos.Validate(path);
  const QuietHdf5 quiet;
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  try {
    WriteFile(tmp, demos);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw Error(Str("cannot rename '", tmp, "' to '", path, "': ", reason));
  }
}

namespace {

Handle OpenForReading(const Reader& r, const std::string& path) {
  if (::access(path.c_str(), R_OK) != 0)
    r.Fail("", Str("cannot read the file: ", std::strerror(errno)));
  if (H5Fis_hdf5(path.c_str()) <= 0)
    r.Fail("", Str("not an HDF5 file (or its header is corrupt)", Hdf5Reason()));
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) r.Fail("", Str("cannot open the HDF5 file; it may be truncated or corrupt", Hdf5Reason()));
  return file;
}

// The episode groups of `file` for the task `demos->info`, checked against the stated totals.
void ReadEpisodes(const Reader& r, hid_t file, const std::string& path, Demonstrations* demos) {
  const auto names = EpisodeNames(r, file);
  if (names.empty()) r.Fail("", "no 'episode_<id>' groups");
  for (const auto& [id, name] : names) demos->episodes.push_back(ReadEpisode(r, file, demos->info, id, name));

  // the stated totals guard against a file that lost episodes
  const int64_t total_episodes = r.IntAttributeOr(file, "", "total_episodes", -1);
  if (total_episodes >= 0 && total_episodes != static_cast<int64_t>(names.size()))
    r.Fail("", Str("attribute total_episodes is ", total_episodes, " but the file holds ",
                   names.size(), " episode groups"));
  const int64_t total_steps = r.IntAttributeOr(file, "", "total_steps", -1);
  if (total_steps >= 0 && total_steps != demos->total_steps())
    r.Fail("", Str("attribute total_steps is ", total_steps, " but the episodes hold ",
                   demos->total_steps(), " steps"));
  demos->Validate(path);
}

}  // namespace

Demonstrations LoadEpisodes(const std::string& path, const DemoInfo& info) {
  const QuietHdf5 quiet;
  const Reader r(path);
  const Handle file = OpenForReading(r, path);
  Demonstrations demos;
  demos.info = info;
  ReadEpisodes(r, file.get(), path, &demos);
  return demos;
}

Demonstrations LoadDemonstrations(const std::string& path) {
  const QuietHdf5 quiet;
  const Reader r(path);
  const Handle file = OpenForReading(r, path);

  Demonstrations demos;
  DemoInfo& info = demos.info;
  // a file from elsewhere may lack our format marker; if present it must be ours and not newer
  if (H5Aexists(file.get(), "format") > 0) {
    const std::string format = r.StringAttribute(file.get(), "", "format");
    if (format != kFormatName) r.Fail("", Str("format is '", format, "', expected '", kFormatName, "'"));
    const int64_t version = r.IntAttribute(file.get(), "", "format_version");
    if (version < 1 || version > kDemoFormatVersion)
      r.Fail("", Str("format_version ", version, " is not supported (this build reads 1 to ",
                     kDemoFormatVersion, ")"));
  }
  info.env_id = r.StringAttribute(file.get(), "", "env_id");
  // the sizes are ints everywhere after this
  const auto int_attribute = [&](const char* name) {
    const int64_t value = r.IntAttribute(file.get(), "", name);
    if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
      r.Fail("", Str("attribute ", name, " = ", value, " is out of range"));
    return static_cast<int>(value);
  };
  info.horizon = int_attribute("horizon");
  info.obs_dim = int_attribute("obs_dim");
  info.act_dim = int_attribute("act_dim");
  info.action_n = int_attribute("action_n");
  if (H5Aexists(file.get(), "producer") > 0)
    info.producer = r.StringAttribute(file.get(), "", "producer");
  if (H5Aexists(file.get(), "commit") > 0) info.commit = r.StringAttribute(file.get(), "", "commit");
  if (info.obs_dim < 1 || info.act_dim < 1 || info.horizon < 1 || info.action_n < 0)
    r.Fail("", Str("attributes obs_dim = ", info.obs_dim, ", act_dim = ", info.act_dim,
                   ", horizon = ", info.horizon, ", action_n = ", info.action_n,
                   " must be >= 1, >= 1, >= 1, >= 0"));

  ReadEpisodes(r, file.get(), path, &demos);
  return demos;
}

void CheckDemonstrationsMatch(const Demonstrations& demos, const std::string& path,
                              const std::string& env_id, int obs_dim) {
  if (demos.info.env_id != env_id)
    throw Error(Str("demonstrations '", path, "' were recorded on '", demos.info.env_id,
                    "', expected '", env_id, "'"));
  if (obs_dim >= 0 && demos.info.obs_dim != obs_dim)
    throw Error(Str("demonstrations '", path, "' have obs_dim ", demos.info.obs_dim,
                    ", expected ", obs_dim, " for '", env_id, "'"));
}

}  // namespace thor::data
