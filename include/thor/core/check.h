// Always-on invariant checks for programming errors (bugs abort with the values involved).
// Bad user input is not a bug: validate it and throw thor::Error instead (see error.h).
#ifndef THOR_CORE_CHECK_H_
#define THOR_CORE_CHECK_H_

#include <sstream>
#include <string>

namespace thor::internal {

[[noreturn]] void CheckFailed(const char* file, int line, const char* condition,
                              const std::string& detail);

template <typename A, typename B>
std::string FormatPair(const A& a, const B& b) {
  std::ostringstream out;
  out.precision(17);
  out << "(" << a << " vs " << b << ")";
  return out.str();
}

}  // namespace thor::internal

#define THOR_CHECK(cond)                                                 \
  do {                                                                   \
    if (!(cond)) ::thor::internal::CheckFailed(__FILE__, __LINE__, #cond, ""); \
  } while (0)

#define THOR_CHECK_MSG(cond, msg)                                          \
  do {                                                                     \
    if (!(cond)) {                                                         \
      std::ostringstream thor_check_stream_;                               \
      thor_check_stream_ << msg;                                           \
      ::thor::internal::CheckFailed(__FILE__, __LINE__, #cond,             \
                                    thor_check_stream_.str());             \
    }                                                                      \
  } while (0)

#define THOR_CHECK_OP_(a, b, op)                                              \
  do {                                                                        \
    const auto& thor_a_ = (a);                                                \
    const auto& thor_b_ = (b);                                                \
    if (!(thor_a_ op thor_b_))                                                \
      ::thor::internal::CheckFailed(__FILE__, __LINE__, #a " " #op " " #b,    \
                                    ::thor::internal::FormatPair(thor_a_, thor_b_)); \
  } while (0)

#define THOR_CHECK_EQ(a, b) THOR_CHECK_OP_(a, b, ==)
#define THOR_CHECK_NE(a, b) THOR_CHECK_OP_(a, b, !=)
#define THOR_CHECK_LT(a, b) THOR_CHECK_OP_(a, b, <)
#define THOR_CHECK_LE(a, b) THOR_CHECK_OP_(a, b, <=)
#define THOR_CHECK_GT(a, b) THOR_CHECK_OP_(a, b, >)
#define THOR_CHECK_GE(a, b) THOR_CHECK_OP_(a, b, >=)

#ifdef NDEBUG
#define THOR_DCHECK(cond) \
  do {                    \
  } while (0)
#define THOR_DCHECK_EQ(a, b) THOR_DCHECK(true)
#define THOR_DCHECK_LT(a, b) THOR_DCHECK(true)
#else
#define THOR_DCHECK(cond) THOR_CHECK(cond)
#define THOR_DCHECK_EQ(a, b) THOR_CHECK_EQ(a, b)
#define THOR_DCHECK_LT(a, b) THOR_CHECK_LT(a, b)
#endif

#endif  // THOR_CORE_CHECK_H_
