#include "thor/core/logger.h"

#include "thor/core/format.h"

#include <cmath>
#include <limits>

#include "thor/core/check.h"
#include "thor/core/error.h"

namespace thor {

Logger::Logger(const std::string& csv_path, const std::string& jsonl_path) {
  if (!csv_path.empty()) {
    csv_ = std::fopen(csv_path.c_str(), "w");
    if (!csv_) throw Error(Str("cannot open '", csv_path, "' for writing"));
  }
  if (!jsonl_path.empty()) {
    jsonl_ = std::fopen(jsonl_path.c_str(), "w");
    if (!jsonl_) throw Error(Str("cannot open '", jsonl_path, "' for writing"));
  }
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
}

}  // namespace thor
