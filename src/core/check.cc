#include "thor/core/check.h"

#include <cstdio>
#include <cstdlib>

namespace thor::internal {

void CheckFailed(const char* file, int line, const char* condition, const std::string& detail) {
  std::fprintf(stderr, "%s:%d: THOR_CHECK failed: %s %s\n", file, line, condition, detail.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace thor::internal
