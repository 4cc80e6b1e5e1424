// Counts heap allocations of the whole test program, for "no allocation in Step" tests. Linking
// allocation_counter.cc replaces the global operator new, so a test binary that uses it gets its own
// executable (see tests/envs/CMakeLists.txt).
#ifndef THOR_TESTS_TESTING_ALLOCATION_COUNTER_H_
#define THOR_TESTS_TESTING_ALLOCATION_COUNTER_H_

namespace thor::testing {

// Calls of operator new since the program started.
long AllocationCount();

}  // namespace thor::testing

#endif  // THOR_TESTS_TESTING_ALLOCATION_COUNTER_H_
