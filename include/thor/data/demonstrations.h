// Expert demonstrations (docs/method.md §10) and their HDF5 file, in Minari's layout so that h5py or
// Minari-style loaders read them and users can bring their own demonstrations in the same layout.
//
// File layout (format "thor-demonstrations", version 1):
//   /                      attributes: format (string), format_version (int64), env_id (string),
//                          horizon (int64, the time limit H), obs_dim, act_dim (int64),
//                          action_n (int64: number of discrete actions, 0 for a Box action space),
//                          total_steps, total_episodes (int64), producer (string: JSON config of the
//                          command that wrote the file), commit (string: git commit of the producer)
//   /episode_<id>/         one group per episode; attributes id, total_steps, seed (int64)
//     observations         float64 (T+1, obs_dim): s_0 .. s_T, raw (unfiltered)
//     actions              int64 (T,) for a discrete action space, float64 (T, act_dim) for a Box
//     rewards              float64 (T,): the task's own rewards r_0 .. r_{T-1}
//     terminations         bool (T,) (HDF5 enum of int8 FALSE=0/TRUE=1, as h5py writes bool)
//     truncations          bool (T,)
//     time_steps           int64 (T+1,): the step index t of each observation (t_0 = 0 for an
//                          episode that starts at reset); consecutive. Optional when reading
//                          (a file from elsewhere without it is taken as 0 .. T).
// Reading accepts float32 observations and rewards, integer or bool flags, (T, 1) discrete actions,
// and (T+1,) observations for obs_dim = 1. Unknown groups and datasets (e.g. Minari's `infos`) are
// ignored. Episodes are ordered by id.
#ifndef THOR_DATA_DEMONSTRATIONS_H_
#define THOR_DATA_DEMONSTRATIONS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "thor/core/types.h"

namespace thor::data {

// One episode s_0, a_0, r_0, ..., s_{T-1}, a_{T-1}, r_{T-1}, s_T. One sample per column.
struct Episode {
  int64_t id = 0;
  int64_t seed = -1;                  // reset seed of the episode, -1 if unknown
  Mat observations;                   // obs_dim x (T+1)
  Mat actions;                        // act_dim x T (discrete: 1 x T holding the integer index)
  Vec rewards;                        // T
  std::vector<uint8_t> terminations;  // T: 1 where the step reached an absorbing state
  std::vector<uint8_t> truncations;   // T: 1 where the step reached the time limit
  std::vector<int64_t> time_steps;    // T+1: the step index t of observations.col(j)

  int length() const { return static_cast<int>(rewards.size()); }
  // Whether the value after the last state is known to be 0: terminated, or reached the horizon H.
  bool Finished(int horizon) const;
};

// Description of the task and the producer, stored as file attributes.
struct DemoInfo {
  std::string env_id;
  int horizon = 0;   // the time limit H
  int obs_dim = 0;
  int act_dim = 0;
  int action_n = 0;  // number of discrete actions; 0 for a Box action space
  std::string producer = "{}";  // JSON config of the command that wrote the file
  std::string commit;           // git commit of the producer
  // Store observations as float32 (exact for tasks whose Gymnasium observation is float32, and what
  // Minari's loader expects of a float32 observation space); reading accepts either.
  bool float32_observations = false;
};

struct Demonstrations {
  DemoInfo info;
  std::vector<Episode> episodes;

  int64_t total_steps() const;
  // Throws thor::Error naming `where`, the episode and the field if an episode is inconsistent
  // (sizes, time steps, flags, discrete actions out of range, non-finite values).
  void Validate(const std::string& where) const;
};

inline constexpr int kDemoFormatVersion = 1;

// Writes `demos` to `path` atomically (a temporary file in the same directory, then rename).
// Validates first; throws thor::Error on bad content or I/O failure.
void SaveDemonstrations(const std::string& path, const Demonstrations& demos);

// Reads and validates a file. Throws thor::Error naming the file, the episode and the dataset on a
// missing or unreadable file, a missing group/dataset/attribute, wrong shapes or types, or
// inconsistent content.
Demonstrations LoadDemonstrations(const std::string& path);

// Reads the episodes of a file that holds no task attributes, such as the main_data.hdf5 of a Minari
// dataset (Minari keeps the task in metadata.json): the task is `info`; root attributes, when present,
// are not read, except that stated totals must match. Throws as LoadDemonstrations.
Demonstrations LoadEpisodes(const std::string& path, const DemoInfo& info);

// Throws thor::Error naming `path` if `demos` were not recorded on `env_id` with this observation
// size (obs_dim < 0 skips that check).
void CheckDemonstrationsMatch(const Demonstrations& demos, const std::string& path,
                              const std::string& env_id, int obs_dim);

}  // namespace thor::data

#endif  // THOR_DATA_DEMONSTRATIONS_H_
