// Checkpoint format: see include/thor/algos/checkpoint.h.
#include "thor/algos/checkpoint.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "thor/core/check.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/rng.h"
#include "thor/nn/mlp.h"

namespace thor::algos {
namespace {

constexpr char kMagic[8] = {'T', 'H', 'O', 'R', 'P', 'O', 'L', '\0'};
constexpr size_t kFixedHeader = 32;

template <typename T>
void Put(std::string* out, T value) {
  char buf[sizeof(T)];
  std::memcpy(buf, &value, sizeof(T));  // the project targets little-endian x86-64
  out->append(buf, sizeof(T));
}

template <typename T>
T Get(const std::string& in, size_t at) {
  T value;
  std::memcpy(&value, in.data() + at, sizeof(T));
  return value;
}

uint64_t Checksum(const char* data, size_t size) { return HashName(std::string_view(data, size)); }

}  // namespace

std::string EncodeCheckpoint(const nn::Policy& policy, const nn::ObsFilter& filter, const Json& meta) {
  Json header;
  header["kind"] = policy.kind() == nn::PolicyKind::kCategorical ? "categorical" : "gaussian";
  header["obs_dim"] = policy.obs_dim();
  header["action_size"] = policy.action_size();
  header["hidden"] = policy.net().hidden();
  header["activation"] = EnumName(policy.net().activation());
  header["precision"] = EnumName(policy.net().precision());
  header["init_log_std"] = 0.0;
  header["filter_dim"] = filter.dim();
  header["filter_clip"] = filter.clip();
  header["filter_count"] = filter.count();
  header["meta"] = meta;
  const std::string text = header.dump();
  const Vec params = policy.GetParams();
  const uint64_t payload = uint64_t(params.size() + 2 * filter.dim());
  std::string out(kMagic, 8);
  Put<uint32_t>(&out, kCheckpointVersion);
  Put<uint32_t>(&out, 0);
  Put<uint64_t>(&out, text.size());
  Put<uint64_t>(&out, payload);
  out += text;
  for (Index i = 0; i < params.size(); ++i) Put<double>(&out, params[i]);
  for (Index i = 0; i < filter.dim(); ++i) Put<double>(&out, filter.mean()[i]);
  for (Index i = 0; i < filter.dim(); ++i) Put<double>(&out, filter.m2()[i]);
  Put<uint64_t>(&out, Checksum(out.data(), out.size()));
  return out;
}

PolicyCheckpoint DecodeCheckpoint(const std::string& bytes, const std::string& where) {
  Require(bytes.size() >= kFixedHeader + 8,
          Str(where, ": not a THOR policy checkpoint or truncated (", bytes.size(), " bytes)"));
  Require(std::memcmp(bytes.data(), kMagic, 8) == 0, Str(where, ": not a THOR policy checkpoint (bad magic)"));
  const uint32_t version = Get<uint32_t>(bytes, 8);
  Require(version == kCheckpointVersion,
          Str(where, ": checkpoint format version ", version, " is not supported (expected ", kCheckpointVersion, ")"));
  const uint64_t header_len = Get<uint64_t>(bytes, 16);
  const uint64_t payload = Get<uint64_t>(bytes, 24);
  Require(header_len < (uint64_t(1) << 32) && payload < (uint64_t(1) << 40),
          Str(where, ": corrupt checkpoint (implausible sizes)"));
  const uint64_t expected = kFixedHeader + header_len + 8 * payload + 8;
  Require(bytes.size() >= expected,
          Str(where, ": truncated checkpoint (expected ", expected, " bytes, got ", bytes.size(), ")"));
  Require(bytes.size() == expected,
          Str(where, ": corrupt checkpoint (", bytes.size() - expected, " trailing bytes)"));
  Require(Get<uint64_t>(bytes, expected - 8) == Checksum(bytes.data(), expected - 8),
          Str(where, ": corrupt checkpoint (checksum mismatch)"));
  Json h;
  try {
    h = Json::parse(bytes.substr(kFixedHeader, header_len));
  } catch (const nlohmann::json::exception& e) {
    throw Error(Str(where, ": corrupt checkpoint header: ", e.what()));
  }
  std::string kind, activation, precision = "float64";
  int obs_dim = 0, action_size = 0, filter_dim = 0;
  std::vector<int> hidden;
  double init_log_std = 0, clip = 5;
  int64_t count = 0;
  ReadKey(h, "kind", &kind, where);
  ReadKey(h, "obs_dim", &obs_dim, where);
  ReadKey(h, "action_size", &action_size, where);
  ReadKey(h, "hidden", &hidden, where);
  ReadKey(h, "activation", &activation, where);
  ReadKey(h, "precision", &precision, where);
  ReadKey(h, "init_log_std", &init_log_std, where);
  ReadKey(h, "filter_dim", &filter_dim, where);
  ReadKey(h, "filter_clip", &clip, where);
  ReadKey(h, "filter_count", &count, where);
  Require(kind == "categorical" || kind == "gaussian", Str(where, ": unknown policy kind '", kind, "'"));
  Require(obs_dim > 0 && action_size > 0 && filter_dim == obs_dim,
          Str(where, ": inconsistent dimensions in the checkpoint header"));
  for (int h_size : hidden) Require(h_size > 0, Str(where, ": hidden sizes must be > 0, got ", h_size));
  Require(std::isfinite(init_log_std) && std::isfinite(clip) && clip > 0 && count >= 0,
          Str(where, ": init_log_std, filter_clip (> 0) and filter_count (>= 0) are out of range"));
  // the payload holds the policy's parameters and the filter's moments: check the count the header
  // implies before the policy is allocated (the payload is bounded by the file's size)
  std::vector<int> sizes{obs_dim};
  sizes.insert(sizes.end(), hidden.begin(), hidden.end());
  sizes.push_back(action_size);
  const int64_t net_params = nn::MlpParamCount(sizes, static_cast<int64_t>(payload));
  const int64_t needed =
      net_params < 0 ? -1 : net_params + (kind == "gaussian" ? action_size : 0) + 2 * int64_t(obs_dim);
  Require(needed >= 0 && uint64_t(needed) == payload,
          Str(where, ": checkpoint payload holds ", payload, " numbers, the header's policy needs ",
              needed < 0 ? "more" : std::to_string(needed)));
  PolicyCheckpoint ck;
  ck.policy = nn::Policy(kind == "categorical" ? nn::PolicyKind::kCategorical : nn::PolicyKind::kGaussian, obs_dim,
                         action_size, hidden, ParseEnum<nn::Activation>(activation), init_log_std);
  Require(precision == "float64" || precision == "float32",
          Str(where, ": precision must be 'float64' or 'float32', got '", precision, "'"));
  ck.policy.set_precision(ParseEnum<nn::Precision>(precision));
  THOR_CHECK_EQ(ck.policy.num_params() + 2 * obs_dim, needed);  // the count above is the policy's
  size_t at = kFixedHeader + header_len;
  Vec params(ck.policy.num_params()), mean(obs_dim), m2(obs_dim);
  for (Index i = 0; i < params.size(); ++i, at += 8) params[i] = Get<double>(bytes, at);
  for (Index i = 0; i < obs_dim; ++i, at += 8) mean[i] = Get<double>(bytes, at);
  for (Index i = 0; i < obs_dim; ++i, at += 8) m2[i] = Get<double>(bytes, at);
  Require(params.allFinite() && mean.allFinite() && m2.allFinite() && (m2.array() >= 0).all(),
          Str(where, ": corrupt checkpoint (non-finite parameters or negative filter moments)"));
  ck.policy.SetParams(params);
  ck.filter = nn::ObsFilter(obs_dim, clip);
  ck.filter.SetState(count, mean, m2);
  ck.meta = h.value("meta", Json::object());
  return ck;
}

void SaveCheckpoint(const std::string& path, const nn::Policy& policy, const nn::ObsFilter& filter,
                    const Json& meta) {
  WriteFileAtomic(path, EncodeCheckpoint(policy, filter, meta));
}

PolicyCheckpoint LoadCheckpoint(const std::string& path) { return DecodeCheckpoint(ReadFile(path), path); }

}  // namespace thor::algos
