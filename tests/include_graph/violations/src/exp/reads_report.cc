// Fixture of the include-graph check (tests/CMakeLists.txt): exp includes report, an arrow up (an
// experiment that needs a report to run).
#include "thor/exp/sweep.h"
#include "thor/report/curves.h"
