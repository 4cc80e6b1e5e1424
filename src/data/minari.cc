#include "thor/data/minari.h"

#include <sys/stat.h>

#include <cmath>
#include <regex>
#include <string>

#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/json_config.h"

namespace thor::data {
namespace {

constexpr const char* kMinariVersion = "0.5.3";  // the Minari whose format this follows
constexpr const char* kMainFile = "main_data.hdf5";
constexpr const char* kMetadataFile = "metadata.json";
constexpr const char* kNamespaceMetadataFile = "namespace_metadata.json";

bool IsDirectory(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// A JSON number as Python's json module writes it: Infinity and -Infinity for the infinite bounds.
std::string JsonNumber(double v) {
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  if (std::isnan(v)) return "NaN";
  return FormatDouble(v);
}

std::string JsonList(const Vec& v, int n, double fill) {
  std::string out = "[";
  for (int i = 0; i < n; ++i) out += Str(i ? ", " : "", JsonNumber(v.size() ? v[i] : fill));
  return out + "]";
}

// serialize_space of a Box: {"type": "Box", "dtype", "shape", "low", "high"}.
std::string BoxJson(const MinariBox& box, int dim, const std::string& what) {
  if ((box.low.size() != 0 && box.low.size() != dim) || box.low.size() != box.high.size())
    throw Error(Str("Minari ", what, ": bounds of ", box.low.size(), " and ", box.high.size(),
                    " components for a space of ", dim));
  const double inf = std::numeric_limits<double>::infinity();
  return Str("{\"type\": \"Box\", \"dtype\": \"", box.dtype, "\", \"shape\": [", dim, "], \"low\": ",
             JsonList(box.low, dim, -inf), ", \"high\": ", JsonList(box.high, dim, inf), "}");
}

// Elements of a JSON list (of a parsed space) as a count, checking the shape is one-dimensional.
int SpaceDim(const Json& space, const std::string& where) {
  const std::string type = space.value("type", "");
  if (type == "Discrete") return 1;
  if (type != "Box") throw Error(Str(where, ": space type '", type, "' is not supported (Box or Discrete)"));
  const Json& shape = space.at("shape");
  if (!shape.is_array() || shape.size() != 1 || !shape[0].is_number_integer() || shape[0].get<int>() < 1)
    throw Error(Str(where, ": a Box space of shape ", shape.dump(), "; only one-dimensional shapes are read"));
  return shape[0].get<int>();
}

// A space of metadata.json: a JSON string (Minari's) or, leniently, an object.
Json ParseSpace(const Json& metadata, const char* key, const std::string& where) {
  if (!metadata.contains(key)) throw Error(Str(where, ": missing key '", key, "'"));
  const Json& v = metadata[key];
  try {
    return v.is_string() ? Json::parse(v.get<std::string>()) : v;
  } catch (const Json::parse_error& e) {
    // Python's json writes Infinity, which is not JSON; the bounds do not matter for reading
    std::string text = v.get<std::string>();
    text = std::regex_replace(text, std::regex("-?Infinity|NaN"), "null");
    try {
      return Json::parse(text);
    } catch (const Json::parse_error&) {
      throw Error(Str(where, ": key '", key, "' is not a serialised space: ", e.what()));
    }
  }
}

}  // namespace

std::string MinariDataPath(const std::string& root, const std::string& dataset_id) {
  return root + "/" + dataset_id + "/data";
}

std::vector<std::string> MinariNamespaces(const std::string& dataset_id) {
  std::vector<std::string> out;
  for (size_t slash = dataset_id.find('/'); slash != std::string::npos; slash = dataset_id.find('/', slash + 1))
    out.push_back(dataset_id.substr(0, slash));
  return out;
}

void SaveMinariDataset(const std::string& root, const Demonstrations& demos, const MinariDatasetSpec& spec) {
  // Minari's dataset id pattern, (namespace/)name-v<version>, with the version it needs to parse one
  static const std::regex kId(R"(^(?:[-_\w][-_\w/]*[-_\w]+/)?[-_\w]+?-v\d+$)");
  Require(std::regex_match(spec.dataset_id, kId),
          Str("Minari dataset id '", spec.dataset_id, "' is malformed: use (namespace/)name-v<version>, e.g. "
              "thor/acrobot/expert-v0"));
  const DemoInfo& info = demos.info;
  demos.Validate("Minari dataset " + spec.dataset_id);

  // the episodes, numbered 0..N-1 as Minari reads them
  Demonstrations out = demos;
  for (size_t i = 0; i < out.episodes.size(); ++i) out.episodes[i].id = static_cast<int64_t>(i);
  out.info.float32_observations = spec.observation_space.dtype == "float32";
  const std::string data_dir = MinariDataPath(root, spec.dataset_id);
  MakeDirs(data_dir);
  SaveDemonstrations(data_dir + "/" + kMainFile, out);

  // metadata.json
  const std::string observation_space = BoxJson(spec.observation_space, info.obs_dim, "observation space");
  const std::string action_space =
      info.action_n > 0
          ? Str("{\"type\": \"Discrete\", \"dtype\": \"int64\", \"start\": 0, \"n\": ", info.action_n, "}")
          : BoxJson(spec.action_space, info.act_dim, "action space");
  const Json env_spec{
      {"id", spec.env_spec_id.empty() ? "thor/" + info.env_id : spec.env_spec_id},
      {"entry_point", spec.entry_point},
      {"reward_threshold", std::isnan(spec.reward_threshold) ? Json(nullptr) : Json(spec.reward_threshold)},
      {"nondeterministic", false},
      {"max_episode_steps", info.horizon},
      {"order_enforce", true},
      {"disable_env_checker", false},
      {"kwargs", {{"env_id", info.env_id}, {"horizon", info.horizon}}},
      {"additional_wrappers", Json::array()},
      {"vector_entry_point", nullptr}};
  Json metadata{{"dataset_id", spec.dataset_id},
                {"total_episodes", out.episodes.size()},
                {"total_steps", out.total_steps()},
                {"data_format", "hdf5"},
                {"minari_version", kMinariVersion},
                {"observation_space", observation_space},
                {"action_space", action_space},
                {"env_spec", env_spec.dump()}};
  if (!spec.algorithm_name.empty()) metadata["algorithm_name"] = spec.algorithm_name;
  if (!spec.description.empty()) metadata["description"] = spec.description;
  WriteFileAtomic(data_dir + "/" + kMetadataFile, metadata.dump(1) + "\n");

  // namespace_metadata.json, {} as Minari writes it for a namespace made with a dataset
  for (const std::string& ns : MinariNamespaces(spec.dataset_id)) {
    const std::string path = root + "/" + ns + "/" + kNamespaceMetadataFile;
    if (!FileExists(path)) WriteFileAtomic(path, "{}");
  }
}

bool IsMinariDataset(const std::string& path) {
  return IsDirectory(path) &&
         (FileExists(path + "/" + kMetadataFile) || FileExists(path + "/data/" + kMetadataFile));
}

Demonstrations LoadMinariDataset(const std::string& path) {
  const std::string data_dir = FileExists(path + "/" + kMetadataFile) ? path : path + "/data";
  const std::string metadata_path = data_dir + "/" + kMetadataFile;
  if (!FileExists(metadata_path))
    throw Error(Str("Minari dataset '", path, "': no ", kMetadataFile, " in it or in its data/ directory"));
  const Json metadata = ReadJsonFile(metadata_path);
  const std::string& where = metadata_path;
  if (metadata.value("data_format", "hdf5") != "hdf5")
    throw Error(Str(where, ": data_format '", metadata.value("data_format", ""), "' is not read (only hdf5)"));

  // the task: env_spec's kwargs (THOR's datasets) or its id; H from kwargs or max_episode_steps
  DemoInfo info;
  Json env_spec = Json::object();
  if (metadata.contains("env_spec") && !metadata["env_spec"].is_null()) {
    const Json& e = metadata["env_spec"];
    try {
      env_spec = e.is_string() ? Json::parse(e.get<std::string>()) : e;
    } catch (const Json::parse_error& err) {
      throw Error(Str(where, ": env_spec is not JSON: ", err.what()));
    }
  }
  const Json kwargs = env_spec.value("kwargs", Json::object());
  if (kwargs.is_object() && kwargs.contains("env_id") && kwargs["env_id"].is_string()) {
    info.env_id = kwargs["env_id"].get<std::string>();
  } else if (env_spec.contains("id") && env_spec["id"].is_string()) {
    info.env_id = env_spec["id"].get<std::string>();
    if (info.env_id.rfind("thor/", 0) == 0) info.env_id = info.env_id.substr(5);
  } else {
    throw Error(Str(where, ": env_spec names no task (no id), so the demonstrations' task is unknown"));
  }
  if (kwargs.is_object() && kwargs.contains("horizon") && kwargs["horizon"].is_number_integer()) {
    info.horizon = kwargs["horizon"].get<int>();
  } else if (env_spec.contains("max_episode_steps") && env_spec["max_episode_steps"].is_number_integer()) {
    info.horizon = env_spec["max_episode_steps"].get<int>();
  } else {
    throw Error(Str(where, ": env_spec gives no max_episode_steps, so the time limit H is unknown"));
  }

  // dimensions from the spaces
  const Json observation_space = ParseSpace(metadata, "observation_space", where);
  const Json action_space = ParseSpace(metadata, "action_space", where);
  info.obs_dim = SpaceDim(observation_space, where + ": observation_space");
  if (observation_space.value("type", "") != "Box")
    throw Error(Str(where, ": observation_space must be a Box"));
  info.act_dim = SpaceDim(action_space, where + ": action_space");
  if (action_space.value("type", "") == "Discrete") {
    if (action_space.value("start", 0) != 0)
      throw Error(Str(where, ": a Discrete action space starting at ", action_space.value("start", 0),
                      " is not read (start 0 only)"));
    info.action_n = action_space.at("n").get<int>();
  }
  info.float32_observations = observation_space.value("dtype", "") == "float32";
  info.producer = Json{{"minari_dataset", metadata.value("dataset_id", "")},
                       {"minari_version", metadata.value("minari_version", "")}}
                      .dump();

  Demonstrations demos = LoadEpisodes(data_dir + "/" + kMainFile, info);
  const auto stated = [&](const char* key, int64_t actual) {
    if (metadata.contains(key) && metadata[key].is_number_integer() && metadata[key].get<int64_t>() != actual)
      throw Error(Str(where, ": ", key, " is ", metadata[key].get<int64_t>(), " but ", kMainFile, " holds ",
                      actual));
  };
  stated("total_episodes", static_cast<int64_t>(demos.episodes.size()));
  stated("total_steps", demos.total_steps());
  return demos;
}

Demonstrations ReadDemonstrations(const std::string& path) {
  return IsDirectory(path) ? LoadMinariDataset(path) : LoadDemonstrations(path);
}

}  // namespace thor::data
