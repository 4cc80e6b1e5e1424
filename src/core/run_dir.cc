#include "thor/core/run_dir.h"

#include <ctime>
#include <filesystem>

#include "thor/core/build_info.h"
#include "thor/core/file_io.h"

namespace thor {

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm_utc{};
  gmtime_r(&now, &tm_utc);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &tm_utc);
  return buffer;
}

RunDir::RunDir(const std::string& path, const Json& config, uint64_t seed, const std::string& command_line,
               const Json& provenance)
    : path_(path) {
  MakeDirs(path_);
  // the directory's own entry, so that a run that has started is still there after a power loss
  std::filesystem::path self = std::filesystem::absolute(path_);
  if (!self.has_filename()) self = self.parent_path();  // "dir/"
  SyncDirectory(self.parent_path().string());
  std::error_code ec;
  std::filesystem::remove(File("summary.json"), ec);
  Json record = {{"config", config},         {"seed", seed},
                 {"commit", GitCommit()},    {"vector_isa", VectorIsa()},
                 {"command_line", command_line}, {"started_at", UtcNow()}};
  for (const auto& [key, value] : provenance.items()) record[key] = value;
  WriteFileAtomic(File("config.json"), record.dump(2) + "\n");
}

RunDir RunDir::Open(const std::string& path) {
  RunDir dir;
  dir.path_ = path;
  return dir;
}

void RunDir::Finish(Json summary, const std::string& status) const {
  summary["status"] = status;
  summary["finished_at"] = UtcNow();
  summary["commit"] = GitCommit();
  WriteFileAtomic(File("summary.json"), summary.dump(2) + "\n");
}

namespace {

// The status of a finished run's summary.json ("" when there is none or it does not parse).
std::string SummaryStatus(const std::string& path) {
  const std::string file = path + "/summary.json";
  if (!FileExists(file)) return "";
  try {
    return ReadJsonFile(file).value("status", "");
  } catch (const Error&) {
    return "";
  }
}

}  // namespace

bool RunDir::IsFinished(const std::string& path) {
  const std::string status = SummaryStatus(path);
  return status == "complete" || status == "diverged";
}

bool RunDir::IsDiverged(const std::string& path) { return SummaryStatus(path) == "diverged"; }

}  // namespace thor
