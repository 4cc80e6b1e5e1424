// Per-iteration metrics: Record() key/value pairs, then Dump() one row to CSV (progress.csv), JSONL and,
// optionally, a human-readable line. Keys are fixed and namespaced (`rollout/ep_reward_mean`); the CSV
// column set is fixed by the first Dump and a later unknown key is a bug.
#ifndef THOR_CORE_LOGGER_H_
#define THOR_CORE_LOGGER_H_

#include <cstdint>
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
  // Where the files stand after the last Dump (everything before is flushed).
  struct Offsets {
    int64_t csv = 0, jsonl = 0;
  };
  // Reopens files a Logger wrote, cut back to `resume_at` (Offsets() of that Logger) so that rows
  // written after it are dropped, to append the next rows; the columns are the CSV's header. Throws
  // thor::Error naming the file if it is shorter than the offset or has no header.
  Logger(const std::string& csv_path, const std::string& jsonl_path, const Offsets& resume_at);
  Offsets offsets() const;
  // Flushes and fsyncs both files, so that what offsets() reports is on disk (a run state records
  // it); throws thor::Error naming the file on failure.
  void Sync();
  ~Logger();
  Logger(const Logger&) = delete;
  Logger& operator=(const Logger&) = delete;

  void Record(const std::string& key, double value);
  // Writes the recorded row and clears it.
  void Dump();

  // Value recorded under `key` in the current row (NaN if absent).
  double Get(const std::string& key) const;

 private:
  // Throws thor::Error naming the file when a write since the last check failed (a full disk).
  void CheckWritten() const;

  std::string csv_path_, jsonl_path_;
  std::FILE* csv_ = nullptr;
  std::FILE* jsonl_ = nullptr;
  std::vector<std::string> columns_;
  std::vector<std::pair<std::string, double>> row_;
};

// Formats a double so that it reads back to the same value (17 significant digits, "nan"/"inf").
// The cells of one line of the CSV a Logger writes (no quoting: its cells are numbers and keys).
std::vector<std::string> SplitCsvLine(const std::string& line);

// The numbers of a CSV that a Logger wrote (a run's progress.csv), by column: the one reader of such
// files, through which a resumed run's curve, the reports and the Python package read them.
struct CsvTable {
  std::vector<std::string> header;           // column names, in the file's order
  std::vector<std::vector<double>> columns;  // columns[c][r]: row r's cell of column c, as strtod reads it
  // Rows after the header.
  size_t rows() const;
  // The column named `name` (nullptr when the file has none).
  const std::vector<double>* Find(const std::string& name) const;
};

// Reads `csv_path`: an empty file gives an empty table, empty lines are skipped. Throws thor::Error
// naming the file when it cannot be read, and the row when its cells do not match the header's.
CsvTable ReadCsvTable(const std::string& csv_path);

}  // namespace thor

#endif  // THOR_CORE_LOGGER_H_
