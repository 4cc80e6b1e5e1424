// Numbers and vectors written as text, as `thor env replay` takes them: a vector is comma-separated
// numbers ("0.1,-2,3e-4"); a sequence of vectors is either separated by ';' on one line
// ("1;0;1") or written one per line in a file, with blank lines and lines starting with '#' skipped.
// Every number must be finite. Errors throw thor::Error naming the item and component.
#ifndef THOR_CORE_NUMBER_TEXT_H_
#define THOR_CORE_NUMBER_TEXT_H_

#include <string>
#include <vector>

#include "thor/core/types.h"

namespace thor {

// A finite double from `text` (surrounding white space allowed); `what` names the value in the error.
double ParseFiniteNumber(const std::string& text, const std::string& what);

// Comma-separated finite numbers; component i is named "`what` component i" in errors.
Vec ParseNumberList(const std::string& text, const std::string& what);

// Vectors separated by ';' (a trailing ';' is allowed); vector i is named "`item` i" (from 1).
std::vector<Vec> ParseNumberListSequence(const std::string& text, const std::string& item);

// One vector per line; blank lines and lines whose first non-blank character is '#' are skipped.
// Vector i (from 1, counting the vectors, not the lines) is named "`item` i".
std::vector<Vec> ParseNumberListLines(const std::string& text, const std::string& item);

}  // namespace thor

#endif  // THOR_CORE_NUMBER_TEXT_H_
