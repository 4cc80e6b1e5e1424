#include "targets.h"

#include <unistd.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string_view>
#include <utility>
#include <vector>

#include "thor/algos/checkpoint.h"
#include "thor/algos/oracle_file.h"
#include "thor/algos/policy_search.h"
#include "thor/core/json_config.h"
#include "thor/core/number_text.h"
#include "thor/core/rng.h"
#include "thor/data/demonstrations.h"
#include "thor/exp/experiment_config.h"
#include "thor/tabular/mdp_json.h"

namespace thor::fuzz {

const std::string& ScratchPath(const char* name) {
  // one file per loader and process, in memory (/dev/shm) where there is one; the set only grows
  // by the fixed list of loaders above
  static std::vector<std::pair<std::string, std::string>> paths;
  for (const auto& [n, p] : paths)
    if (n == name) return p;
  const char* tmp = std::getenv("TMPDIR");
  const std::string dir = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : (tmp != nullptr ? tmp : "/tmp");
  paths.emplace_back(name, dir + "/thor_fuzz_" + name + "_" + std::to_string(::getpid()));
  return paths.back().second;
}

const std::string& WriteScratch(const char* name, const std::string& bytes) {
  const std::string& path = ScratchPath(name);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  // a scratch file that cannot be written breaks the harness, not the loader
  if (f == nullptr || (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) ||
      std::fclose(f) != 0) {
    std::perror(path.c_str());
    std::abort();
  }
  return path;
}

void LoadCheckpointBytes(const std::string& bytes) { algos::DecodeCheckpoint(bytes, "fuzz input"); }

std::string ResealCheckpoint(std::string bytes) {
  if (bytes.size() < 8) return bytes;
  // FNV-1a 64 (thor::HashName) of every byte before it, little-endian
  const uint64_t sum = HashName(std::string_view(bytes.data(), bytes.size() - 8));
  std::memcpy(bytes.data() + bytes.size() - 8, &sum, sizeof(sum));
  return bytes;
}

void LoadOracleBytes(const std::string& bytes) { algos::ReadOracleFile(WriteScratch("oracle", bytes)); }

std::string ResealOracle(const std::string& bytes) {
  Json j = Json::parse(bytes, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return "";
  // FNV-1a 64 of the compact dump without "checksum", as SaveOracle writes it
  j.erase("checksum");
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016" PRIx64, HashName(j.dump()));
  j["checksum"] = hex;
  return j.dump();
}

void LoadExperimentConfigBytes(const std::string& bytes) {
  exp::ExperimentConfig::Load(WriteScratch("experiment_config", bytes));
}

void LoadTrainConfigBytes(const std::string& bytes) {
  const size_t split = bytes.find("%%\n");
  const std::string file = split == std::string::npos ? "" : bytes.substr(0, split);
  std::istringstream lines(split == std::string::npos ? bytes : bytes.substr(split + 3));
  std::vector<std::string> assignments;
  for (std::string line; std::getline(lines, line);) assignments.push_back(line);
  algos::RunConfigFile run;
  if (!file.empty()) {
    const std::string& path = WriteScratch("train_config", file);
    run = algos::RunConfigFromJson(ReadJsonFile(path), path);
  }
  // as `thor train` takes them: the file's keys, the --set values over them, then the schedule's keys
  // split off the learner's
  Json keys = algos::RunSettingsJson(run.config, run.schedule);
  for (const std::string& a : assignments) ApplyOverride(&keys, a);
  algos::RunSettingsFromJson(std::move(keys), "--set");
}

void LoadMdpBytes(const std::string& bytes) { tabular::ReadMdpFile(WriteScratch("mdp", bytes)); }

void ParseActionsBytes(const std::string& bytes) {
  ParseNumberListLines(bytes, "action");
  ParseNumberListSequence(bytes, "action");
}

void LoadDemonstrationsBytes(const std::string& bytes) {
  data::LoadDemonstrations(WriteScratch("demonstrations", bytes));
}

}  // namespace thor::fuzz
