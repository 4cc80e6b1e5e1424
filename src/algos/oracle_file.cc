#include "thor/algos/oracle_file.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "thor/algos/oracle.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/json_config.h"
#include "thor/core/rng.h"

namespace thor::algos {
namespace {

constexpr const char* kOracleFormat = "thor-oracle";
constexpr int kOracleFormatVersion = 2;

std::vector<double> ToVector(const Vec& v) { return {v.data(), v.data() + v.size()}; }

}  // namespace

void SaveOracle(const std::string& path, const MlpOracle& oracle, const std::string& env_id,
                double discount, const Json& meta) {
  Json body{{"format", kOracleFormat},
            {"format_version", kOracleFormatVersion},
            {"env_id", env_id},
            {"horizon", oracle.horizon()},
            {"obs_dim", oracle.obs_dim()},
            {"discount", discount},
            {"input_mean", ToVector(oracle.input_mean())},
            {"input_std", ToVector(oracle.input_std())},
            {"target_mean", oracle.target_mean()},
            {"target_scale", oracle.target_scale()},
            {"time_input", oracle.time_input()},
            {"network", Json::parse(oracle.net().ToJsonString())},
            {"meta", meta}};
  body["checksum"] = JsonChecksum(body);
  WriteFileAtomic(path, body.dump(1) + "\n");
}

OracleFile ReadOracleFile(const std::string& path) {
  const std::string where = Str("oracle '", path, "'");
  Json j;
  try {
    j = Json::parse(ReadFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw Error(Str(where, ": not valid JSON (truncated or corrupt file?): ", e.what()));
  }
  Require(j.is_object(), where + ": expected a JSON object");
  std::string format;
  ReadKey(j, "format", &format, where);
  Require(format == kOracleFormat,
          Str(where, ": format is '", format, "', expected '", kOracleFormat, "'"));
  int version = 0;
  ReadKey(j, "format_version", &version, where);
  Require(version >= 1 && version <= kOracleFormatVersion,
          Str(where, ": format_version ", version, " is not supported (this build reads 1 to ",
              kOracleFormatVersion, ")"));
  RejectUnknownKeys(j,
                    {"format", "format_version", "env_id", "horizon", "obs_dim", "discount",
                     "input_mean", "input_std", "target_mean", "target_scale", "time_input", "network",
                     "meta", "checksum"},
                    where);
  for (const char* key : {"env_id", "horizon", "obs_dim", "discount", "input_mean", "input_std",
                          "target_mean", "target_scale", "network", "checksum"})
    Require(j.contains(key), Str(where, ": missing key '", key, "'"));

  // the checksum covers everything else
  std::string checksum;
  ReadKey(j, "checksum", &checksum, where);
  Json body = j;
  body.erase("checksum");
  Require(checksum == JsonChecksum(body),
          Str(where, ": checksum mismatch (stored ", checksum, ", computed ", JsonChecksum(body),
              "): the file was modified or damaged"));

  OracleFile file;
  int horizon = 0, obs_dim = 0;
  std::vector<double> mean, std_dev;
  double target_mean = 0.0, target_scale = 1.0;
  ReadKey(j, "env_id", &file.env_id, where);
  ReadKey(j, "horizon", &horizon, where);
  ReadKey(j, "obs_dim", &obs_dim, where);
  ReadKey(j, "discount", &file.discount, where);
  ReadKey(j, "input_mean", &mean, where);
  ReadKey(j, "input_std", &std_dev, where);
  ReadKey(j, "target_mean", &target_mean, where);
  ReadKey(j, "target_scale", &target_scale, where);
  bool time_input = true;
  if (version >= 2) {
    Require(j.contains("time_input"), Str(where, ": missing key 'time_input' (format_version 2)"));
    ReadKey(j, "time_input", &time_input, where);
  }
  if (j.contains("meta")) file.meta = j["meta"];
  file.checksum = checksum;
  Require(horizon >= 1, Str(where, ": horizon must be >= 1, got ", horizon));
  Require(obs_dim >= 1, Str(where, ": obs_dim must be >= 1, got ", obs_dim));
  Require(mean.size() == size_t(obs_dim) + 1 && std_dev.size() == size_t(obs_dim) + 1,
          Str(where, ": input_mean and input_std need obs_dim + 1 = ", obs_dim + 1, " entries, got ",
              mean.size(), " and ", std_dev.size()));
  for (double s : std_dev)
    Require(s > 0 && std::isfinite(s), Str(where, ": input_std entries must be > 0, got ", s));
  Require(std::isfinite(target_mean) && target_scale > 0 && std::isfinite(target_scale),
          Str(where, ": target_mean must be finite and target_scale > 0"));
  nn::Mlp net = nn::Mlp::FromJsonString(j["network"].dump(), where + " network");
  Require(net.in_dim() == obs_dim + 1 && net.out_dim() == 1,
          Str(where, ": the network maps ", net.in_dim(), " -> ", net.out_dim(), ", expected ",
              obs_dim + 1, " -> 1"));
  Require(net.params().allFinite(), where + ": the network has non-finite parameters");
  file.oracle = MlpOracle(std::move(net), Eigen::Map<const Vec>(mean.data(), Index(mean.size())),
                          Eigen::Map<const Vec>(std_dev.data(), Index(std_dev.size())), target_mean,
                          target_scale, horizon, time_input);
  return file;
}

std::unique_ptr<CostToGoOracle> LoadOracle(const std::string& path) {
  return std::make_unique<MlpOracle>(ReadOracleFile(path).oracle);
}

}  // namespace thor::algos
