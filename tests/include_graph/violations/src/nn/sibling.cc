// Fixture of the include-graph check (tests/CMakeLists.txt): nn includes envs, two modules of one level.
#include "thor/envs/env.h"
#include "thor/nn/mlp.h"
