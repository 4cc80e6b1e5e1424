#include "testing/run_files.h"

#include <filesystem>
#include <sstream>
#include <vector>

#include "thor/core/file_io.h"
#include "thor/core/logger.h"

namespace thor::testing {

std::string ProgressWithoutTime(const std::string& dir) {
  std::istringstream in(ReadFile(dir + "/progress.csv"));
  std::string line, out;
  int wall = -1;
  for (bool header = true; std::getline(in, line); header = false) {
    const std::vector<std::string> cells = SplitCsvLine(line);
    for (size_t i = 0; header && i < cells.size(); ++i)
      if (cells[i] == "time/wall_s" || cells[i] == "wall_s") wall = int(i);
    for (size_t i = 0; i < cells.size(); ++i)
      if (int(i) != wall) out += cells[i] + ",";
    out += "\n";
  }
  return out;
}

std::vector<std::string> FileLines(const std::string& path) {
  std::istringstream in(ReadFile(path));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::map<std::string, std::string> DirectorySnapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const auto mtime = entry.last_write_time().time_since_epoch().count();
    files[entry.path().filename().string()] = std::to_string(mtime) + "\n" + ReadFile(entry.path().string());
  }
  return files;
}

}  // namespace thor::testing
