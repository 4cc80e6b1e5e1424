// thor::Error: the one exception type for bad input, I/O and parse failures.
// The CLI turns it into a message on stderr and exit status 2.
#ifndef THOR_CORE_ERROR_H_
#define THOR_CORE_ERROR_H_

#include <sstream>
#include <stdexcept>
#include <string>

namespace thor {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// Builds a message from streamable pieces: throw Error(Str("key '", key, "' must be > 0, got ", v)).
template <typename... Args>
std::string Str(const Args&... args) {
  std::ostringstream out;
  out.precision(17);
  (out << ... << args);
  return out.str();
}

// Throws thor::Error with `message` if `!ok`; for validating user input.
inline void Require(bool ok, const std::string& message) {
  if (!ok) throw Error(message);
}

}  // namespace thor

#endif  // THOR_CORE_ERROR_H_
