#include "dense_kernels.h"

#include <cstdint>
#include <cstring>

#include "thor/core/check.h"

namespace thor::nn::kernels {
namespace {

// Eight doubles: one AVX-512 register where the machine has them, two or four narrower ones (or
// scalar code) elsewhere; GCC and Clang lower the arithmetic to what -march allows.
using V = double __attribute__((vector_size(64)));
using VI = int64_t __attribute__((vector_size(64)));
constexpr int kLanes = 8;

inline V Load(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void Store(double* p, V v) { std::memcpy(p, &v, sizeof v); }
inline V Splat(double x) { return V{} + x; }

// tanh on eight lanes (accuracy in the header): tanh|x| = -m / (2 + m) with m = expm1(-2|x|),
// which has no cancellation near 0.
inline V TanhV(V x) {
  const VI sign_bit = VI{} + INT64_MIN;
  const VI sign = (VI)x & sign_bit;
  const V ax = (V)((VI)x & ~sign_bit);
  // y = -2|x| >= -40 (beyond, the quotient rounds to 1); y = k ln2 + r with |r| <= ln2 / 2
  V y = -2.0 * ax;
  y = y < -40.0 ? Splat(-40.0) : y;
  constexpr double kMagic = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
  const V t = y * 1.4426950408889634 + kMagic;
  const V kf = t - kMagic;
  V r = y - kf * 6.93147180369123816490e-01;  // ln 2, high part (exact in kf * hi)
  r = r - kf * 1.90821492927058770002e-10;    // ln 2, low part
  // expm1(r) by its Taylor series to r^13 (relative error < 1e-17 for |r| <= ln2 / 2)
  V p = Splat(1.0 / 6227020800.0);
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
  const VI k = (VI)t - (VI)Splat(kMagic);
  const V scale = (V)((k + 1023) << 52);
  const V m = scale * p + (scale - 1.0);
  const V magnitude = -m / (2.0 + m);  // >= 0, but -0 at x = 0
  return (V)(((VI)magnitude & ~sign_bit) | sign);
}

// One register tile: rows [0, 8 MV) of A against C columns of X, then the epilogue.
template <int MV, int C, Epilogue E>
inline void Tile(const double* A, Index lda, Index k, const double* X, Index ldx, double* Y, Index ldy,
                 const double* bias, const double* act) {
  V acc[MV][C] = {};
  for (Index p = 0; p < k; ++p) {
    V a[MV];
    for (int v = 0; v < MV; ++v) a[v] = Load(A + p * lda + kLanes * v);
    for (int c = 0; c < C; ++c) {
      const V x = Splat(X[c * ldx + p]);
      for (int v = 0; v < MV; ++v) acc[v][c] += a[v] * x;
    }
  }
  for (int c = 0; c < C; ++c) {
    for (int v = 0; v < MV; ++v) {
      double* y = Y + c * ldy + kLanes * v;
      V out = acc[v][c];
      if constexpr (E == Epilogue::kAdd) out += Load(y);
      if constexpr (E == Epilogue::kBias || E == Epilogue::kBiasTanh) out += Load(bias + kLanes * v);
      if constexpr (E == Epilogue::kBiasTanh) out = TanhV(out);
      if constexpr (E == Epilogue::kTanhGrad) {
        const V a = Load(act + c * ldy + kLanes * v);
        out *= 1.0 - a * a;
      }
      Store(y, out);
    }
  }
}

// Rows [r, r + 8 MV) of the output for C columns, dispatched on the rows left.
template <int C, Epilogue E>
inline void Columns(const double* A, Index m, Index k, const double* X, Index ldx, double* Y, Index ldy,
                    const double* bias, const double* act) {
  Index r = 0;
  for (; r + 4 * kLanes <= m; r += 4 * kLanes)
    Tile<4, C, E>(A + r, m, k, X, ldx, Y + r, ldy, bias + (bias ? r : 0), act + (act ? r : 0));
  const double* b = bias + (bias ? r : 0);
  const double* t = act + (act ? r : 0);
  switch ((m - r) / kLanes) {
    case 3: Tile<3, C, E>(A + r, m, k, X, ldx, Y + r, ldy, b, t); break;
    case 2: Tile<2, C, E>(A + r, m, k, X, ldx, Y + r, ldy, b, t); break;
    case 1: Tile<1, C, E>(A + r, m, k, X, ldx, Y + r, ldy, b, t); break;
    default: break;
  }
}

template <Epilogue E>
void GemmWith(const double* A, Index m, Index k, const double* X, Index ldx, Index n, double* Y, Index ldy,
              const double* bias, const double* act) {
  constexpr int kCols = 6;
  Index j = 0;
  for (; j + kCols <= n; j += kCols)
    Columns<kCols, E>(A, m, k, X + j * ldx, ldx, Y + j * ldy, ldy, bias, act ? act + j * ldy : nullptr);
  for (; j < n; ++j) Columns<1, E>(A, m, k, X + j * ldx, ldx, Y + j * ldy, ldy, bias, act ? act + j * ldy : nullptr);
}

// G[:, 0:C) of rows [0, 8 MV) += sum_j Y(:, j) X(0:C, j)^T.
template <int MV, int C>
inline void OuterTile(const double* Y, Index ldy, const double* X, Index ldx, Index n, double* G, Index ldg) {
  V acc[MV][C] = {};
  for (Index j = 0; j < n; ++j) {
    V y[MV];
    for (int v = 0; v < MV; ++v) y[v] = Load(Y + j * ldy + kLanes * v);
    for (int c = 0; c < C; ++c) {
      const V x = Splat(X[j * ldx + c]);
      for (int v = 0; v < MV; ++v) acc[v][c] += y[v] * x;
    }
  }
  for (int c = 0; c < C; ++c)
    for (int v = 0; v < MV; ++v) {
      double* g = G + c * ldg + kLanes * v;
      Store(g, Load(g) + acc[v][c]);
    }
}

template <int MV>
void OuterRows(const double* Y, Index ldy, const double* X, Index k, Index ldx, Index n, double* G, Index ldg) {
  Index p = 0;
  for (; p + 6 <= k; p += 6) OuterTile<MV, 6>(Y, ldy, X + p, ldx, n, G + p * ldg, ldg);
  switch (k - p) {
    case 5: OuterTile<MV, 5>(Y, ldy, X + p, ldx, n, G + p * ldg, ldg); break;
    case 4: OuterTile<MV, 4>(Y, ldy, X + p, ldx, n, G + p * ldg, ldg); break;
    case 3: OuterTile<MV, 3>(Y, ldy, X + p, ldx, n, G + p * ldg, ldg); break;
    case 2: OuterTile<MV, 2>(Y, ldy, X + p, ldx, n, G + p * ldg, ldg); break;
    case 1: OuterTile<MV, 1>(Y, ldy, X + p, ldx, n, G + p * ldg, ldg); break;
    default: break;
  }
}

}  // namespace

void Gemm(Epilogue epilogue, const double* A, Index m, Index k, const double* X, Index ldx, Index n, double* Y,
          Index ldy, const double* bias, const double* act) {
  THOR_CHECK(RowsSupported(m));
  THOR_CHECK((epilogue != Epilogue::kBias && epilogue != Epilogue::kBiasTanh) || bias != nullptr);
  THOR_CHECK(epilogue != Epilogue::kTanhGrad || act != nullptr);
  switch (epilogue) {
    case Epilogue::kStore: return GemmWith<Epilogue::kStore>(A, m, k, X, ldx, n, Y, ldy, nullptr, nullptr);
    case Epilogue::kAdd: return GemmWith<Epilogue::kAdd>(A, m, k, X, ldx, n, Y, ldy, nullptr, nullptr);
    case Epilogue::kBias: return GemmWith<Epilogue::kBias>(A, m, k, X, ldx, n, Y, ldy, bias, nullptr);
    case Epilogue::kBiasTanh: return GemmWith<Epilogue::kBiasTanh>(A, m, k, X, ldx, n, Y, ldy, bias, nullptr);
    case Epilogue::kTanhGrad: return GemmWith<Epilogue::kTanhGrad>(A, m, k, X, ldx, n, Y, ldy, nullptr, act);
  }
}

void AddOuterProducts(const double* Y, Index m, Index ldy, const double* X, Index k, Index ldx, Index n, double* G) {
  THOR_CHECK(RowsSupported(m));
  Index r = 0;
  for (; r + 4 * kLanes <= m; r += 4 * kLanes) OuterRows<4>(Y + r, ldy, X, k, ldx, n, G + r, m);
  switch ((m - r) / kLanes) {
    case 3: OuterRows<3>(Y + r, ldy, X, k, ldx, n, G + r, m); break;
    case 2: OuterRows<2>(Y + r, ldy, X, k, ldx, n, G + r, m); break;
    case 1: OuterRows<1>(Y + r, ldy, X, k, ldx, n, G + r, m); break;
    default: break;
  }
}

void Tanh(double* x, Index count) {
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
    double tail[kLanes] = {};
    std::memcpy(tail, x + i, sizeof(double) * size_t(count - i));
    Store(tail, TanhV(Load(tail)));
    std::memcpy(x + i, tail, sizeof(double) * size_t(count - i));
  }
}

}  // namespace thor::nn::kernels
