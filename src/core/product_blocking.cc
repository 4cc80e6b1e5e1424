#include "thor/core/product_blocking.h"

#include <Eigen/Core>

namespace thor {

void FixProductBlocking() {
  Eigen::setCpuCacheSizes(kProductBlockingL1, Eigen::l2CacheSize(), Eigen::l3CacheSize());
}

void UseFixedProductBlocking() {
  static const bool fixed = (FixProductBlocking(), true);
  (void)fixed;
}

}  // namespace thor
