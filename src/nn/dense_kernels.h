// Matrix kernels for the MLP's hidden layers, where Eigen's general GEMM loses half the machine:
// the shapes are a small weight matrix (m x k, m and k about 32-64) against a long batch of columns,
// so there is nothing to gain from packing and blocking, and bias, tanh and tanh' can be fused into
// the store of each register tile instead of costing extra passes over memory.
//
// All matrices are column-major with an explicit leading dimension (distance between columns), so
// blocks of a batch (middleCols of an Eigen matrix) are passed as a pointer and its outer stride.
// The register tiles hold 8 doubles or 16 floats per vector: the kernels take m a multiple of that
// (RowsSupported); other layers (the output layer) stay with Eigen.
#ifndef THOR_NN_DENSE_KERNELS_H_
#define THOR_NN_DENSE_KERNELS_H_

#include "thor/core/types.h"

namespace thor::nn::kernels {

// Lanes of T in one 64-byte vector: 8 doubles or 16 floats.
template <typename T>
constexpr int Lanes() {
  return int(64 / sizeof(T));
}

// True when the kernels take an output of `rows` rows (a multiple of the lanes).
template <typename T>
bool RowsSupported(Index rows) {
  return rows > 0 && rows % Lanes<T>() == 0;
}

// What happens to each tile of A X before it is stored to Y.
enum class Epilogue {
  kStore,         // Y = A X
  kAdd,           // Y += A X
  kBias,          // Y = A X + b
  kBiasTanh,      // Y = tanh(A X + b)
  kTanhGrad,      // Y = (A X) * (1 - T^2), T the tanh activations (same shape and stride as Y)
};

// Y (m x n) = epilogue(A X) with A (m x k, leading dimension m), X (k x n, leading dimension ldx),
// Y with leading dimension ldy; `bias` (m) for the bias epilogues, `act` for kTanhGrad.
// T is double or float.
template <typename T>
void Gemm(Epilogue epilogue, const T* A, Index m, Index k, const T* X, Index ldx, Index n, T* Y, Index ldy,
          const T* bias = nullptr, const T* act = nullptr);

// G (m x k, leading dimension m) += Y X^T with Y (m x n, leading dimension ldy) and X (k x n,
// leading dimension ldx): the weight gradient of a layer, summed over the batch's columns.
template <typename T>
void AddOuterProducts(const T* Y, Index m, Index ldy, const T* X, Index k, Index ldx, Index n, T* G);

// x <- tanh(x) for `count` contiguous values, from expm1 (see dense_kernels.cc); the tests bound its
// error against std::tanh (double: relative 1e-15; float: a few float ulps).
template <typename T>
void Tanh(T* x, Index count);

}  // namespace thor::nn::kernels

#endif  // THOR_NN_DENSE_KERNELS_H_
