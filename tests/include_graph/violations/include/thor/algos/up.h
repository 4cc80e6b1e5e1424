// Fixture of the include-graph check (tests/CMakeLists.txt): algos includes exp, an arrow up.
#include "thor/core/types.h"
#include "thor/exp/sweep.h"
