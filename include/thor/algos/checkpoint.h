// Policy checkpoints: the policy (architecture and parameters) with its observation filter, in a
// versioned binary file (docs in the .cc header comment, repeated here):
//
//   bytes 0-7    magic "THORPOL\0"
//   bytes 8-11   format version (uint32, little-endian), currently 1
//   bytes 12-15  0 (reserved)
//   bytes 16-23  header length H in bytes (uint64)
//   bytes 24-31  payload length P in doubles (uint64)
//   H bytes      JSON header: kind, obs_dim, action_size, hidden, activation, precision (optional,
//                float64 when absent), init_log_std, filter_dim, filter_clip, filter_count, plus the
//                caller's "meta" object
//   8 P bytes    doubles: policy parameters, filter mean, filter sum of squared deviations
//   8 bytes      FNV-1a 64 checksum of every byte before it (uint64)
//
// Loading checks the magic, the version, the exact file size (truncation and trailing bytes), the
// checksum (corruption) and the header's consistency, and throws thor::Error naming the file.
#ifndef THOR_ALGOS_CHECKPOINT_H_
#define THOR_ALGOS_CHECKPOINT_H_

#include <string>

#include "thor/core/json_config.h"
#include "thor/nn/obs_filter.h"
#include "thor/nn/policy.h"

namespace thor::algos {

constexpr uint32_t kCheckpointVersion = 1;

struct PolicyCheckpoint {
  nn::Policy policy;
  nn::ObsFilter filter;
  Json meta;  // e.g. env id, iteration
};

std::string EncodeCheckpoint(const nn::Policy& policy, const nn::ObsFilter& filter, const Json& meta);
PolicyCheckpoint DecodeCheckpoint(const std::string& bytes, const std::string& where);

// Atomic write / validated read of a checkpoint file.
void SaveCheckpoint(const std::string& path, const nn::Policy& policy, const nn::ObsFilter& filter,
                    const Json& meta);
PolicyCheckpoint LoadCheckpoint(const std::string& path);

}  // namespace thor::algos

#endif  // THOR_ALGOS_CHECKPOINT_H_
