// One blocking of Eigen's matrix products on every CPU, so that a binary's numbers do not depend on
// the machine it runs on.
#ifndef THOR_CORE_PRODUCT_BLOCKING_H_
#define THOR_CORE_PRODUCT_BLOCKING_H_

#include <cstddef>

namespace thor {

// The L1 data cache size Eigen's products are blocked for. Eigen reads the CPU's own at run time and
// splits a product's inner dimension into slices that fit it, summing slice by slice: the same
// binary then rounds differently on a CPU with another L1. Measured: a float64 TRPO expert
// (Swimmer, 25000-step batches) trained on a CPU with a 32 KiB L1 and rerun on one with 48 KiB parts
// in the first iteration's policy step. 32 KiB keeps the numbers of runs made on such CPUs (the
// Figure 2 experts among them).
inline constexpr std::ptrdiff_t kProductBlockingL1 = 32 * 1024;

// Makes Eigen block its products for kProductBlockingL1 (L2 and L3, which change only the speed, stay
// the CPU's). Not thread-safe: call it before products run on other threads (UseFixedProductBlocking
// does, once).
void FixProductBlocking();

// FixProductBlocking, once per process and thread-safe: every network's construction calls it, so any
// program that trains gets the fixed blocking before its first product.
void UseFixedProductBlocking();

}  // namespace thor

#endif  // THOR_CORE_PRODUCT_BLOCKING_H_
