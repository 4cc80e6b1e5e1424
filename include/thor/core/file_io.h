// Crash-safe file output: results are written to a temporary file in the same directory, flushed
// and renamed over the target, so a reader never sees a half-written file.
#ifndef THOR_CORE_FILE_IO_H_
#define THOR_CORE_FILE_IO_H_

#include <string>

namespace thor {

// Writes `content` to `path` atomically (tmp + fsync + rename). Throws thor::Error on failure.
void WriteFileAtomic(const std::string& path, const std::string& content);

// Reads a whole file. Throws thor::Error naming the path if it cannot be read.
std::string ReadFile(const std::string& path);

// Creates a directory and its parents; throws thor::Error on failure.
void MakeDirs(const std::string& path);

bool FileExists(const std::string& path);

}  // namespace thor

#endif  // THOR_CORE_FILE_IO_H_
