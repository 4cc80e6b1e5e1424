// How a failed THOR_CHECK ends: by default it prints the values and aborts (a bug in the library). A
// host that must survive such a bug calls SetCheckFailuresThrow(true), and a failed check throws
// CheckFailure instead: the Python module does, since an abort would end the user's interpreter.
#ifndef THOR_CORE_CHECK_FAILURE_H_
#define THOR_CORE_CHECK_FAILURE_H_

#include <stdexcept>
#include <string>

namespace thor {

// What a failed THOR_CHECK throws once SetCheckFailuresThrow(true): file, line, condition and values.
class CheckFailure : public std::logic_error {
 public:
  explicit CheckFailure(const std::string& what) : std::logic_error(what) {}
};

// Process-wide: false (the default) aborts on a failed check, true throws CheckFailure.
void SetCheckFailuresThrow(bool do_throw);

}  // namespace thor

#endif  // THOR_CORE_CHECK_FAILURE_H_
