// Scalar and Eigen types used across THOR-cpp: double precision, one sample per column.
#ifndef THOR_CORE_TYPES_H_
#define THOR_CORE_TYPES_H_

#include <Eigen/Core>
#include <cstdint>

namespace thor {

using Scalar = double;
using Index = Eigen::Index;
using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
using RowVec = Eigen::Matrix<Scalar, 1, Eigen::Dynamic>;
using IVec = Eigen::Matrix<int, Eigen::Dynamic, 1>;

}  // namespace thor

#endif  // THOR_CORE_TYPES_H_
