#include "thor/core/logger.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "thor/core/check.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"

namespace thor {

Logger::Logger(const std::string& csv_path, const std::string& jsonl_path)
    : csv_path_(csv_path), jsonl_path_(jsonl_path) {
  if (!csv_path.empty()) {
    csv_ = std::fopen(csv_path.c_str(), "w");
    if (!csv_) throw Error(Str("cannot open '", csv_path, "' for writing"));
  }
  if (!jsonl_path.empty()) {
    jsonl_ = std::fopen(jsonl_path.c_str(), "w");
    if (!jsonl_) throw Error(Str("cannot open '", jsonl_path, "' for writing"));
  }
}

namespace {

// `path` cut back to `size` bytes and opened for appending.
std::FILE* ReopenAt(const std::string& path, int64_t size) {
  std::error_code ec;
  const auto have = std::filesystem::file_size(path, ec);
  if (ec || int64_t(have) < size)
    throw Error(Str("cannot resume '", path, "': ", ec ? ec.message() : Str("it holds ", have, " bytes, the run state ", size)));
  std::filesystem::resize_file(path, std::uintmax_t(size), ec);
  if (ec) throw Error(Str("cannot resume '", path, "': ", ec.message()));
  std::FILE* f = std::fopen(path.c_str(), "a");
  if (!f) throw Error(Str("cannot open '", path, "' for appending"));
  return f;
}

}  // namespace

Logger::Logger(const std::string& csv_path, const std::string& jsonl_path, const Offsets& resume_at)
    : csv_path_(csv_path), jsonl_path_(jsonl_path) {
  if (!csv_path.empty()) {
    csv_ = ReopenAt(csv_path, resume_at.csv);
    // the columns of the rows to come are those of the header
    std::string header;
    std::ifstream in(csv_path);
    std::getline(in, header);
    if (resume_at.csv > 0) {
      if (header.empty()) throw Error(Str("cannot resume '", csv_path, "': no header line"));
      columns_ = SplitCsvLine(header);
    }
  }
  if (!jsonl_path.empty()) jsonl_ = ReopenAt(jsonl_path, resume_at.jsonl);
}

Logger::Offsets Logger::offsets() const {
  Offsets o;
  if (csv_) o.csv = std::ftell(csv_);
  if (jsonl_) o.jsonl = std::ftell(jsonl_);
  return o;
}

namespace {

void SyncFile(std::FILE* f, const std::string& path) {
  if (f && (std::fflush(f) != 0 || ::fsync(::fileno(f)) != 0))
    throw Error(Str("cannot write '", path, "': ", std::strerror(errno), " when syncing"));
}

}  // namespace

void Logger::Sync() {
  SyncFile(csv_, csv_path_);
  SyncFile(jsonl_, jsonl_path_);
}

Logger::~Logger() {
  if (csv_) std::fclose(csv_);
  if (jsonl_) std::fclose(jsonl_);
}

void Logger::Record(const std::string& key, double value) {
  for (auto& entry : row_) {
    if (entry.first == key) {
      entry.second = value;
      return;
    }
  }
  row_.emplace_back(key, value);
}

double Logger::Get(const std::string& key) const {
  for (const auto& entry : row_)
    if (entry.first == key) return entry.second;
  return std::numeric_limits<double>::quiet_NaN();
}

void Logger::Dump() {
  if (columns_.empty()) {
    for (const auto& entry : row_) columns_.push_back(entry.first);
    if (csv_) {
      for (size_t i = 0; i < columns_.size(); ++i)
        std::fprintf(csv_, "%s%s", i ? "," : "", columns_[i].c_str());
      std::fprintf(csv_, "\n");
    }
  }
  THOR_CHECK_MSG(row_.size() <= columns_.size(), "logger: new key after the first row");
  if (csv_) {
    for (size_t i = 0; i < columns_.size(); ++i) {
      const double value = Get(columns_[i]);
      std::fprintf(csv_, "%s%s", i ? "," : "", FormatDouble(value).c_str());
    }
    std::fprintf(csv_, "\n");
    std::fflush(csv_);
  }
  if (jsonl_) {
    std::fprintf(jsonl_, "{");
    for (size_t i = 0; i < row_.size(); ++i) {
      const double v = row_[i].second;
      // JSON has no NaN or infinity: write null
      std::fprintf(jsonl_, "%s\"%s\":%s", i ? "," : "", row_[i].first.c_str(),
                   std::isfinite(v) ? FormatDouble(v).c_str() : "null");
    }
    std::fprintf(jsonl_, "}\n");
    std::fflush(jsonl_);
  }
  row_.clear();
  CheckWritten();
}

void Logger::CheckWritten() const {
  if (csv_ && std::ferror(csv_)) throw Error(Str("cannot write '", csv_path_, "' (disk full?)"));
  if (jsonl_ && std::ferror(jsonl_)) throw Error(Str("cannot write '", jsonl_path_, "' (disk full?)"));
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

size_t CsvTable::rows() const { return columns.empty() ? 0 : columns[0].size(); }

const std::vector<double>* CsvTable::Find(const std::string& name) const {
  for (size_t c = 0; c < header.size(); ++c)
    if (header[c] == name) return &columns[c];
  return nullptr;
}

CsvTable ReadCsvTable(const std::string& csv_path) {
  std::istringstream in(ReadFile(csv_path));
  CsvTable table;
  std::string line;
  if (!std::getline(in, line)) return table;
  table.header = SplitCsvLine(line);
  table.columns.resize(table.header.size());
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsvLine(line);
    if (cells.size() != table.header.size())
      throw Error(Str(csv_path, ": row ", row, " has ", cells.size(), " cells, the header ", table.header.size()));
    for (size_t c = 0; c < cells.size(); ++c) table.columns[c].push_back(std::strtod(cells[c].c_str(), nullptr));
  }
  return table;
}

}  // namespace thor
