// Numbers as text, one place for every printf-style format of the library and the CLI.
#ifndef THOR_CORE_FORMAT_H_
#define THOR_CORE_FORMAT_H_

#include <string>
#include <string_view>
#include <vector>

namespace thor {

// printf into a std::string.
std::string Printf(const char* format, ...) __attribute__((format(printf, 1, 2)));
// Shortest text that reads back to the same double (%.17g); "nan", "inf", "-inf".
std::string FormatDouble(double value);
// `digits` significant digits (%.Ng): 12 reads 0.6 as 0.6, not 0.59999999999999998.
std::string FormatShort(double value, int digits = 12);
// Fixed point with `digits` decimals (%.Nf).
std::string FormatFixed(double value, int digits);
// `parts` with `separator` between them ("a, b, c"): the lists in messages and tables.
std::string Join(const std::vector<std::string>& parts, std::string_view separator = ", ");

}  // namespace thor

#endif  // THOR_CORE_FORMAT_H_
