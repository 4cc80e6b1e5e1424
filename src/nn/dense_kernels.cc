#include "dense_kernels.h"

#include <cstdint>
#include <cstring>

#include "thor/core/check.h"

namespace thor::nn::kernels {
namespace {

// One 64-byte vector of T: an AVX-512 register where the machine has them, two or four narrower
// ones (or scalar code) elsewhere; GCC and Clang lower the arithmetic to what -march allows.
template <typename T>
struct Simd;
template <>
struct Simd<double> {
  using V = double __attribute__((vector_size(64)));
  using VI = int64_t __attribute__((vector_size(64)));  // the same lanes as integers
};
template <>
struct Simd<float> {
  using V = float __attribute__((vector_size(64)));
  using VI = int32_t __attribute__((vector_size(64)));
};
template <typename T>
using VecOf = typename Simd<T>::V;

template <typename T>
inline VecOf<T> Load(const T* p) {
  VecOf<T> v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <typename T>
inline void Store(T* p, VecOf<T> v) {
  std::memcpy(p, &v, sizeof v);
}
// x in every lane. In the products' inner loops this compiles to a scalar add from memory and a
// register broadcast reused by every row vector of the tile; spellings that let the compiler fold
// the broadcast into each multiply-add instead were measured 10-15% slower (load-bound).
template <typename T>
inline VecOf<T> Splat(T x) {
  return VecOf<T>{} + x;
}

// tanh of eight doubles (accuracy in the header): tanh|x| = -m / (2 + m) with m = expm1(-2|x|),
// which has no cancellation near 0.
inline Simd<double>::V TanhV(Simd<double>::V x) {
  using V = Simd<double>::V;
  using VI = Simd<double>::VI;
  const VI sign_bit = VI{} + INT64_MIN;
  const VI sign = (VI)x & sign_bit;
  const V ax = (V)((VI)x & ~sign_bit);
  // y = -2|x| >= -40 (beyond, the quotient rounds to 1); y = k ln2 + r with |r| <= ln2 / 2
  V y = -2.0 * ax;
  y = y < -40.0 ? Splat<double>(-40.0) : y;
  constexpr double kMagic = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
  const V t = y * 1.4426950408889634 + kMagic;
  const V kf = t - kMagic;
  V r = y - kf * 6.93147180369123816490e-01;  // ln 2, high part (exact in kf * hi)
  r = r - kf * 1.90821492927058770002e-10;    // ln 2, low part
  // expm1(r) by its Taylor series to r^13 (relative error < 1e-17 for |r| <= ln2 / 2)
  V p = Splat<double>(1.0 / 6227020800.0);
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r;
  // expm1(y) = 2^k expm1(r) + (2^k - 1)
  const VI k = (VI)t - (VI)Splat<double>(kMagic);
  const V scale = (V)((k + 1023) << 52);
  const V m = scale * p + (scale - 1.0);
  const V magnitude = -m / (2.0 + m);  // >= 0, but -0 at x = 0
  return (V)(((VI)magnitude & ~sign_bit) | sign);
}

// tanh of sixteen floats, the same way (y >= -20, where the quotient rounds to 1 in float; expm1(r)
// to r^8: relative error < 1e-9 for |r| <= ln2 / 2).
inline Simd<float>::V TanhV(Simd<float>::V x) {
  using V = Simd<float>::V;
  using VI = Simd<float>::VI;
  const VI sign_bit = VI{} + INT32_MIN;
  const VI sign = (VI)x & sign_bit;
  const V ax = (V)((VI)x & ~sign_bit);
  V y = -2.0f * ax;
  y = y < -20.0f ? Splat<float>(-20.0f) : y;
  constexpr float kMagic = 12582912.0f;  // 1.5 * 2^23
  const V t = y * 1.44269504f + kMagic;
  const V kf = t - kMagic;
  V r = y - kf * 0.693145751953125f;  // ln 2, high part (exact in kf * hi)
  r = r - kf * 1.428606765330187e-06f;
  V p = Splat<float>(1.0f / 40320.0f);
  p = p * r + 1.0f / 5040.0f;
  p = p * r + 1.0f / 720.0f;
  p = p * r + 1.0f / 120.0f;
  p = p * r + 1.0f / 24.0f;
  p = p * r + 1.0f / 6.0f;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  p = p * r;
  const VI k = (VI)t - (VI)Splat<float>(kMagic);
  const V scale = (V)((k + 127) << 23);
  const V m = scale * p + (scale - 1.0f);
  const V magnitude = -m / (2.0f + m);
  return (V)(((VI)magnitude & ~sign_bit) | sign);
}

// One register tile: rows [0, MV lanes) of A against C columns of X, then the epilogue.
template <typename T, int MV, int C, Epilogue E>
inline void Tile(const T* A, Index lda, Index k, const T* X, Index ldx, T* Y, Index ldy, const T* bias,
                 const T* act) {
  using V = VecOf<T>;
  constexpr int kLanes = Lanes<T>();
  V acc[MV][C] = {};
  for (Index p = 0; p < k; ++p) {
    V a[MV];
    for (int v = 0; v < MV; ++v) a[v] = Load(A + p * lda + kLanes * v);
    for (int c = 0; c < C; ++c) {
      const V x = Splat<T>(X[c * ldx + p]);
      for (int v = 0; v < MV; ++v) acc[v][c] += a[v] * x;
    }
  }
  for (int c = 0; c < C; ++c) {
    for (int v = 0; v < MV; ++v) {
      T* y = Y + c * ldy + kLanes * v;
      V out = acc[v][c];
      if constexpr (E == Epilogue::kAdd) out += Load(y);
      if constexpr (E == Epilogue::kBias || E == Epilogue::kBiasTanh) out += Load(bias + kLanes * v);
      if constexpr (E == Epilogue::kBiasTanh) out = TanhV(out);
      if constexpr (E == Epilogue::kTanhGrad) {
        const V a = Load(act + c * ldy + kLanes * v);
        out *= T(1) - a * a;
      }
      Store(y, out);
    }
  }
}

// All rows of the output for C columns: tiles of 4 vectors, then the rest.
template <typename T, int C, Epilogue E>
inline void Columns(const T* A, Index m, Index k, const T* X, Index ldx, T* Y, Index ldy, const T* bias,
                    const T* act) {
  constexpr int kLanes = Lanes<T>();
  Index r = 0;
  for (; r + 4 * kLanes <= m; r += 4 * kLanes)
    Tile<T, 4, C, E>(A + r, m, k, X, ldx, Y + r, ldy, bias + (bias ? r : 0), act + (act ? r : 0));
  const T* b = bias + (bias ? r : 0);
  const T* t = act + (act ? r : 0);
  switch ((m - r) / kLanes) {
    case 3: Tile<T, 3, C, E>(A + r, m, k, X, ldx, Y + r, ldy, b, t); break;
    case 2: Tile<T, 2, C, E>(A + r, m, k, X, ldx, Y + r, ldy, b, t); break;
    case 1: Tile<T, 1, C, E>(A + r, m, k, X, ldx, Y + r, ldy, b, t); break;
    default: break;
  }
}

template <typename T, Epilogue E>
void GemmWith(const T* A, Index m, Index k, const T* X, Index ldx, Index n, T* Y, Index ldy, const T* bias,
              const T* act) {
  constexpr int kCols = 6;
  Index j = 0;
  for (; j + kCols <= n; j += kCols)
    Columns<T, kCols, E>(A, m, k, X + j * ldx, ldx, Y + j * ldy, ldy, bias, act ? act + j * ldy : nullptr);
  for (; j < n; ++j)
    Columns<T, 1, E>(A, m, k, X + j * ldx, ldx, Y + j * ldy, ldy, bias, act ? act + j * ldy : nullptr);
}

// G[:, 0:C) of rows [0, MV lanes) += sum_j Y(:, j) X(0:C, j)^T.
template <typename T, int MV, int C>
inline void OuterTile(const T* Y, Index ldy, const T* X, Index ldx, Index n, T* G, Index ldg) {
  using V = VecOf<T>;
  constexpr int kLanes = Lanes<T>();
  V acc[MV][C] = {};
  for (Index j = 0; j < n; ++j) {
    V y[MV];
    for (int v = 0; v < MV; ++v) y[v] = Load(Y + j * ldy + kLanes * v);
    for (int c = 0; c < C; ++c) {
      const V x = Splat<T>(X[j * ldx + c]);
      for (int v = 0; v < MV; ++v) acc[v][c] += y[v] * x;
    }
  }
  for (int c = 0; c < C; ++c)
    for (int v = 0; v < MV; ++v) {
      T* g = G + c * ldg + kLanes * v;
      Store(g, Load(g) + acc[v][c]);
    }
}

template <typename T, int MV>
void OuterRows(const T* Y, Index ldy, const T* X, Index k, Index ldx, Index n, T* G, Index ldg) {
  Index p = 0;
  for (; p + 6 <= k; p += 6) OuterTile<T, MV, 6>(Y, ldy, X + p, ldx, n, G + p * ldg, ldg);
  switch (k - p) {
    case 5: OuterTile<T, MV, 5>(Y, ldy, X + p, ldx, n, G + p * ldg, ldg); break;
    case 4: OuterTile<T, MV, 4>(Y, ldy, X + p, ldx, n, G + p * ldg, ldg); break;
    case 3: OuterTile<T, MV, 3>(Y, ldy, X + p, ldx, n, G + p * ldg, ldg); break;
    case 2: OuterTile<T, MV, 2>(Y, ldy, X + p, ldx, n, G + p * ldg, ldg); break;
    case 1: OuterTile<T, MV, 1>(Y, ldy, X + p, ldx, n, G + p * ldg, ldg); break;
    default: break;
  }
}

}  // namespace

template <typename T>
void Gemm(Epilogue epilogue, const T* A, Index m, Index k, const T* X, Index ldx, Index n, T* Y, Index ldy,
          const T* bias, const T* act) {
  THOR_CHECK(RowsSupported<T>(m));
  THOR_CHECK((epilogue != Epilogue::kBias && epilogue != Epilogue::kBiasTanh) || bias != nullptr);
  THOR_CHECK(epilogue != Epilogue::kTanhGrad || act != nullptr);
  switch (epilogue) {
    case Epilogue::kStore: return GemmWith<T, Epilogue::kStore>(A, m, k, X, ldx, n, Y, ldy, nullptr, nullptr);
    case Epilogue::kAdd: return GemmWith<T, Epilogue::kAdd>(A, m, k, X, ldx, n, Y, ldy, nullptr, nullptr);
    case Epilogue::kBias: return GemmWith<T, Epilogue::kBias>(A, m, k, X, ldx, n, Y, ldy, bias, nullptr);
    case Epilogue::kBiasTanh: return GemmWith<T, Epilogue::kBiasTanh>(A, m, k, X, ldx, n, Y, ldy, bias, nullptr);
    case Epilogue::kTanhGrad: return GemmWith<T, Epilogue::kTanhGrad>(A, m, k, X, ldx, n, Y, ldy, nullptr, act);
  }
}

template <typename T>
void AddOuterProducts(const T* Y, Index m, Index ldy, const T* X, Index k, Index ldx, Index n, T* G) {
  THOR_CHECK(RowsSupported<T>(m));
  constexpr int kLanes = Lanes<T>();
  Index r = 0;
  for (; r + 4 * kLanes <= m; r += 4 * kLanes) OuterRows<T, 4>(Y + r, ldy, X, k, ldx, n, G + r, m);
  switch ((m - r) / kLanes) {
    case 3: OuterRows<T, 3>(Y + r, ldy, X, k, ldx, n, G + r, m); break;
    case 2: OuterRows<T, 2>(Y + r, ldy, X, k, ldx, n, G + r, m); break;
    case 1: OuterRows<T, 1>(Y + r, ldy, X, k, ldx, n, G + r, m); break;
    default: break;
  }
}

template <typename T>
void Tanh(T* x, Index count) {
  using V = VecOf<T>;
  constexpr int kLanes = Lanes<T>();
  // four vectors at a time: the dependent chain of one tanh is long, independent ones overlap
  constexpr Index kUnroll = 4;
  Index i = 0;
  for (; i + kUnroll * kLanes <= count; i += kUnroll * kLanes) {
    V v[kUnroll];
    for (Index u = 0; u < kUnroll; ++u) v[u] = Load(x + i + u * kLanes);
    for (Index u = 0; u < kUnroll; ++u) Store(x + i + u * kLanes, TanhV(v[u]));
  }
  for (; i + kLanes <= count; i += kLanes) Store(x + i, TanhV(Load(x + i)));
  if (i < count) {
    T tail[kLanes] = {};
    std::memcpy(tail, x + i, sizeof(T) * size_t(count - i));
    Store(tail, TanhV(Load(tail)));
    std::memcpy(x + i, tail, sizeof(T) * size_t(count - i));
  }
}

#define THOR_INSTANTIATE_KERNELS(T)                                                                            \
  template void Gemm<T>(Epilogue, const T*, Index, Index, const T*, Index, Index, T*, Index, const T*, const T*); \
  template void AddOuterProducts<T>(const T*, Index, Index, const T*, Index, Index, Index, T*);                 \
  template void Tanh<T>(T*, Index);
THOR_INSTANTIATE_KERNELS(double)
THOR_INSTANTIATE_KERNELS(float)
#undef THOR_INSTANTIATE_KERNELS

}  // namespace thor::nn::kernels
