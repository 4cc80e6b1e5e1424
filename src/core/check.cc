#include "thor/core/check.h"
#include "thor/core/check_failure.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>

namespace thor {
namespace {
std::atomic<bool> check_failures_throw{false};
}  // namespace

void SetCheckFailuresThrow(bool do_throw) { check_failures_throw.store(do_throw); }

}  // namespace thor

namespace thor::internal {

void CheckFailed(const char* file, int line, const char* condition, const std::string& detail) {
  if (check_failures_throw.load()) {
    std::string what = std::string(file) + ":" + std::to_string(line) + ": THOR_CHECK failed: " + condition;
    if (!detail.empty()) what += " " + detail;
    throw CheckFailure(what);
  }
  std::fprintf(stderr, "%s:%d: THOR_CHECK failed: %s %s\n", file, line, condition, detail.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace thor::internal
