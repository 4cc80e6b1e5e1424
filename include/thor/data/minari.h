// Minari datasets (Farama's offline-RL dataset format, Minari 0.5): a directory
// <root>/<dataset_id>/data/ holding main_data.hdf5 (one episode_<i> group per episode, i = 0..N-1, the
// layout of thor/data/demonstrations.h) and metadata.json. `minari.load_dataset(dataset_id)` reads it
// with MINARI_DATASETS_PATH=<root>.
//
// metadata.json (keys from Minari's minari/dataset/minari_storage.py and minari_dataset.py):
//   dataset_id (str), total_episodes, total_steps (int), data_format "hdf5", minari_version (a version
//   Minari reads: "0.5.3"), observation_space and action_space (each a JSON string as Minari's
//   serialize_space writes it: {"type": "Box", "dtype", "shape", "low", "high"} or
//   {"type": "Discrete", "dtype": "int64", "start", "n"}; infinite bounds as JSON's Infinity), env_spec
//   (a JSON string in Gymnasium's EnvSpec.to_json layout: id, entry_point, reward_threshold,
//   nondeterministic, max_episode_steps, order_enforce, disable_env_checker, kwargs,
//   additional_wrappers, vector_entry_point), and optional algorithm_name, description, author.
// THOR's own tasks get env_spec id "thor/<task>" (the Gymnasium id the Python package registers),
// kwargs {"env_id": task, "horizon": H} and max_episode_steps H.
//
// Namespaces (Minari's minari/namespace.py): the dataset id's namespace ("thor/acrobot" for
// "thor/acrobot/expert-v0") and each of its parents ("thor") are directories under <root> that hold a
// namespace_metadata.json, a JSON object of free metadata; Minari's list_local_namespaces lists the
// directories that have one (without descending into a dataset's directory), and creates it as {} for
// the namespaces of a dataset it writes. SaveMinariDataset does the same: it writes {} into every
// namespace directory that has no namespace_metadata.json yet and leaves existing ones alone.
//
// Reading takes the task from metadata.json, since a main_data.hdf5 written by Minari has no task
// attributes: kwargs.env_id, else env_spec.id without a "thor/" prefix; H from kwargs.horizon, else
// env_spec.max_episode_steps; the dimensions from the two spaces.
#ifndef THOR_DATA_MINARI_H_
#define THOR_DATA_MINARI_H_

#include <limits>
#include <string>
#include <vector>

#include "thor/core/types.h"
#include "thor/data/demonstrations.h"

namespace thor::data {

// A Box space as Minari serialises it; empty bounds mean (-inf, inf) in every component.
struct MinariBox {
  std::string dtype = "float64";  // numpy dtype name
  Vec low;
  Vec high;
};

// What metadata.json says beyond the episodes.
struct MinariDatasetSpec {
  std::string dataset_id;         // "(namespace/)name-v<version>", e.g. "thor/acrobot/expert-v0"
  MinariBox observation_space;    // of demos.info.obs_dim components
  MinariBox action_space;         // for a Box action space (demos.info.action_n == 0)
  std::string env_spec_id;        // env_spec.id; "" gives "thor/<env_id>"
  std::string entry_point = "thor.gymnasium_env:ThorEnv";  // env_spec.entry_point
  double reward_threshold = std::numeric_limits<double>::quiet_NaN();  // NaN: null
  std::string algorithm_name;     // optional metadata ("" leaves the key out)
  std::string description;
};

// <root>/<dataset_id>/data
std::string MinariDataPath(const std::string& root, const std::string& dataset_id);

// The namespaces of a dataset id, outermost first: {"thor", "thor/acrobot"} for
// "thor/acrobot/expert-v0", none for "acrobot-v0".
std::vector<std::string> MinariNamespaces(const std::string& dataset_id);

// Writes the dataset `spec.dataset_id` under `root` (episodes renumbered 0..N-1, as Minari indexes
// them) and the namespace_metadata.json of its namespaces. The id must carry a version,
// "(namespace/)name-v<N>" (Minari's parse_dataset_id reads the version as an integer). Throws
// thor::Error on a malformed dataset id, bad content or I/O failure.
void SaveMinariDataset(const std::string& root, const Demonstrations& demos, const MinariDatasetSpec& spec);

// Whether `path` is a Minari dataset directory (<root>/<id> or its data/ subdirectory).
bool IsMinariDataset(const std::string& path);

// Reads a Minari dataset directory (<root>/<id> or <root>/<id>/data). Throws thor::Error naming the
// file and the key on a missing or malformed metadata.json or main_data.hdf5.
Demonstrations LoadMinariDataset(const std::string& path);

// Demonstrations from a file (LoadDemonstrations) or a Minari dataset directory (LoadMinariDataset).
Demonstrations ReadDemonstrations(const std::string& path);

}  // namespace thor::data

#endif  // THOR_DATA_MINARI_H_
