// Facts about the binary recorded in every run directory.
#ifndef THOR_CORE_BUILD_INFO_H_
#define THOR_CORE_BUILD_INFO_H_

namespace thor {

// Git commit the binary was built from ("<sha>-dirty" with uncommitted changes, "unknown" outside git).
const char* GitCommit();

}  // namespace thor

#endif  // THOR_CORE_BUILD_INFO_H_
