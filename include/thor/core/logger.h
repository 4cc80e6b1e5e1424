// Per-iteration metrics: Record() key/value pairs, then Dump() one row to CSV (progress.csv), JSONL and,
// optionally, a human-readable line. Keys are fixed and namespaced (`rollout/ep_reward_mean`); the CSV
// column set is fixed by the first Dump and a later unknown key is a bug.
#ifndef THOR_CORE_LOGGER_H_
#define THOR_CORE_LOGGER_H_

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace thor {

class Logger {
 public:
  Logger() = default;
  // Opens `csv_path` and `jsonl_path` for writing (either may be empty to skip). Throws thor::Error.
  Logger(const std::string& csv_path, const std::string& jsonl_path);
  ~Logger();
  Logger(const Logger&) = delete;
  Logger& operator=(const Logger&) = delete;

  void Record(const std::string& key, double value);
  // Writes the recorded row and clears it.
  void Dump();

  // Value recorded under `key` in the current row (NaN if absent).
  double Get(const std::string& key) const;

 private:
  std::FILE* csv_ = nullptr;
  std::FILE* jsonl_ = nullptr;
  std::vector<std::string> columns_;
  std::vector<std::pair<std::string, double>> row_;
};

// Formats a double so that it reads back to the same value (17 significant digits, "nan"/"inf").
}  // namespace thor

#endif  // THOR_CORE_LOGGER_H_
