#include "dense_kernels.h"

#include <array>
#include <cstdint>
#include <cstring>

#include "thor/core/check.h"

namespace thor::nn::kernels {
namespace {

// One register of T: 64 bytes with AVX-512, 32 elsewhere (GCC and Clang lower 32-byte arithmetic to
// what -march allows: two SSE registers, or scalar code). A wider type than the machine's registers
// would be split by the compiler into register pairs that spill; the layers' row blocks stay 64 bytes
// (Lanes, RowsSupported), so a block is one register or two, and the same layers take the kernels on
// every machine. Each lane sums its own row in the same order at either width: the results agree.
#if defined(__AVX512F__)
constexpr int kRegisterBytes = 64;
#else
constexpr int kRegisterBytes = 32;
#endif
template <typename T>
struct Simd;
template <>
struct Simd<double> {
  using V = double __attribute__((vector_size(kRegisterBytes)));
  using VI = int64_t __attribute__((vector_size(kRegisterBytes)));  // the same lanes as integers
};
template <>
struct Simd<float> {
  using V = float __attribute__((vector_size(kRegisterBytes)));
  using VI = int32_t __attribute__((vector_size(kRegisterBytes)));
};
template <typename T>
using VecOf = typename Simd<T>::V;
// Lanes of T in one register.
template <typename T>
constexpr int RegisterLanes() {
  return int(kRegisterBytes / sizeof(T));
}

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
// x in every lane, one broadcast reused by every row vector of the tile. x - 0, which folds to x (the
// sign of a zero is kept), compiles to one broadcast from memory on AVX2 and AVX-512 alike, which
// BM_CriticPasses finds faster on both than 0 + x (a scalar add from memory and a register broadcast)
// and, on AVX-512, than a broadcast folded into each multiply-add (load-bound there). Only x = -0
// broadcasts differently, and a zero product adds the same to any sum but a zero one, whose
// accumulator starts at +0 and stays +0 under round-to-nearest: the results are the same bits.
template <typename T>
inline VecOf<T> Splat(T x) {
  return x - VecOf<T>{};
}

// Constants of tanh in T: the clamp of y = -2|x| beyond which the quotient rounds to 1; 1.5 *
// 2^(mantissa bits), whose addition rounds to an integer; ln 2 in two parts (the high part ends in
// zero bits, so that k * hi is exact for the k that occur; float takes ln 2 rounded to float in one
// multiply and subtract instead, see TanhInPlace); the exponent's bias and width; and the
// degree of expm1's Taylor series on |r| <= ln2 / 2 (relative error below 1e-17 in double, 1e-9 in
// float).
template <typename T>
struct TanhConstants;
template <>
struct TanhConstants<double> {
  static constexpr double kClamp = -40.0, kMagic = 6755399441055744.0, kLog2e = 1.4426950408889634,
                          kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  static constexpr int kMantissaBits = 52, kExponentBias = 1023, kDegree = 13;
  static constexpr int64_t kSignBit = INT64_MIN;
};
template <>
struct TanhConstants<float> {
  static constexpr float kClamp = -20.0f, kMagic = 12582912.0f, kLog2e = 1.44269504f,
                         kLn2Hi = 0.6931471805599453f, kLn2Lo = 0.0f;
  static constexpr int kMantissaBits = 23, kExponentBias = 127, kDegree = 8;
  static constexpr int32_t kSignBit = INT32_MIN;
};

// 1/n! for n = 0..N, exact factorials in T for the degrees above.
template <typename T, int N>
constexpr std::array<T, N + 1> InverseFactorials() {
  std::array<T, N + 1> c{};
  T factorial = 1;
  for (int n = 0; n <= N; ++n) {
    if (n > 0) factorial *= T(n);
    c[n] = T(1) / factorial;
  }
  return c;
}

// tanh on the lanes of N vectors in place (accuracy in the header): tanh|x| = -m / (2 + m) with
// m = expm1(-2|x|), which has no cancellation near 0, and expm1(y) = 2^k expm1(r) + (2^k - 1) for
// y = k ln2 + r. Each step runs on all N vectors before the next: one vector's steps form a chain of
// dependent operations, and the core overlaps independent chains only as far as its scheduler sees
// ahead, so that vectors done one after another leave it waiting on latency. Every lane takes the same
// operations whatever N is: the results do not depend on it.
template <typename T, int N>
inline void TanhInPlace(VecOf<T>* x) {
  using C = TanhConstants<T>;
  using V = VecOf<T>;
  using VI = typename Simd<T>::VI;
  static constexpr auto kCoefficients = InverseFactorials<T, C::kDegree>();
  const VI sign_bit = VI{} + C::kSignBit;
  VI sign[N];
  V y[N], t[N], r[N], p[N];
#pragma GCC unroll 16
  for (int i = 0; i < N; ++i) {
    sign[i] = (VI)x[i] & sign_bit;
    y[i] = T(-2) * (V)((VI)x[i] & ~sign_bit);
    y[i] = y[i] < C::kClamp ? Splat<T>(C::kClamp) : y[i];
    t[i] = y[i] * C::kLog2e + C::kMagic;
  }
#pragma GCC unroll 16
  for (int i = 0; i < N; ++i) {
    const V kf = t[i] - C::kMagic;
    r[i] = y[i] - kf * C::kLn2Hi;
    // In float, ln 2's rounding error (2e-9) times k (at most 29) moves expm1 by far less than an ulp
    // where it matters (small k; for large k, e^y is negligible against 1), so the low part is dropped.
    if constexpr (C::kLn2Lo != 0) r[i] = r[i] - kf * C::kLn2Lo;
    p[i] = Splat<T>(kCoefficients[C::kDegree]);
  }
#pragma GCC unroll 16
  for (int n = C::kDegree - 1; n >= 1; --n)
#pragma GCC unroll 16
    for (int i = 0; i < N; ++i) p[i] = p[i] * r[i] + kCoefficients[n];
#pragma GCC unroll 16
  for (int i = 0; i < N; ++i) {
    p[i] = p[i] * r[i];
    const VI k = (VI)t[i] - (VI)Splat<T>(C::kMagic);
    const V scale = (V)((k + C::kExponentBias) << C::kMantissaBits);
    // -m >= 0, computed as such (rounding is symmetric: exactly the negation of m) because it is +0 at
    // x = 0, where m is +0: x's sign then goes onto the quotient with one xor of the numerator.
    const V minus_m = (T(1) - scale) - scale * p[i];
    x[i] = (V)((VI)minus_m ^ sign[i]) / (T(2) - minus_m);
  }
}

// Vectors that TanhInPlace takes at a time in the kernels: as many independent chains as keep the core
// busy without spilling its registers, half as many with AVX2's 16 registers as with AVX-512's 32
// (chosen on BM_CriticPasses; double's longer series does better with fewer).
template <typename T>
constexpr int TanhGroup() {
  return (sizeof(T) == 4 ? 12 : 8) * kRegisterBytes / 64;
}

// Registers of rows per tile: a tile holds kTileVectors x C accumulators, with C = 6 columns 24 of
// AVX-512's 32 registers or 12 of AVX2's 16 (4 x 6 tiles of 64-byte vectors needed 48 there and spilled:
// an Acrobot iteration took about 10x as long).
constexpr int kTileVectors = kRegisterBytes == 64 ? 4 : 2;

// One register tile: rows [0, MV lanes) of A against C columns of X, then the epilogue.
template <typename T, int MV, int C, Epilogue E>
inline void Tile(const T* A, Index lda, Index k, const T* X, Index ldx, T* Y, Index ldy, const T* bias,
                 const T* act) {
  using V = VecOf<T>;
  constexpr int kLanes = RegisterLanes<T>();
  V acc[MV][C] = {};
  for (Index p = 0; p < k; ++p) {
    V a[MV];
    for (int v = 0; v < MV; ++v) a[v] = Load(A + p * lda + kLanes * v);
    for (int c = 0; c < C; ++c) {
      const V x = Splat<T>(X[c * ldx + p]);
      for (int v = 0; v < MV; ++v) acc[v][c] += a[v] * x;
    }
  }
  // Unrolled, so that the accumulators stay in registers; a loop over them kept them on the stack,
  // cleared by a call to memset for every tile.
#pragma GCC unroll 8
  for (int c = 0; c < C; ++c) {
#pragma GCC unroll 4
    for (int v = 0; v < MV; ++v) {
      T* y = Y + c * ldy + kLanes * v;
      V out = acc[v][c];
      if constexpr (E == Epilogue::kAdd) out += Load(y);
      if constexpr (E == Epilogue::kBias || E == Epilogue::kBiasTanh) out += Load(bias + kLanes * v);
      if constexpr (E == Epilogue::kTanhGrad) {
        const V a = Load(act + c * ldy + kLanes * v);
        out *= T(1) - a * a;
      }
      Store(y, out);
    }
  }
  // tanh from the stored tile (in L1), whole columns of the tile at a time, at most TanhGroup vectors
  if constexpr (E == Epilogue::kBiasTanh) {
    constexpr int kFit = TanhGroup<T>() / MV;
    static_assert(kFit >= 1, "a group holds at least one column of the tile");
    constexpr int kGroup = C < kFit ? C : kFit;
    int c = 0;
#pragma GCC unroll 24
    for (; c + kGroup <= C; c += kGroup) {
      V v[kGroup * MV];
#pragma GCC unroll 24
      for (int g = 0; g < kGroup; ++g)
#pragma GCC unroll 4
        for (int w = 0; w < MV; ++w) v[g * MV + w] = Load(Y + (c + g) * ldy + kLanes * w);
      TanhInPlace<T, kGroup * MV>(v);
#pragma GCC unroll 24
      for (int g = 0; g < kGroup; ++g)
#pragma GCC unroll 4
        for (int w = 0; w < MV; ++w) Store(Y + (c + g) * ldy + kLanes * w, v[g * MV + w]);
    }
#pragma GCC unroll 24
    for (; c < C; ++c) {
      V v[MV];
#pragma GCC unroll 4
      for (int w = 0; w < MV; ++w) v[w] = Load(Y + c * ldy + kLanes * w);
      TanhInPlace<T, MV>(v);
#pragma GCC unroll 4
      for (int w = 0; w < MV; ++w) Store(Y + c * ldy + kLanes * w, v[w]);
    }
  }
}

// All rows of the output for C columns: tiles of kTileVectors vectors, then the rest.
template <typename T, int C, Epilogue E>
inline void Columns(const T* A, Index m, Index k, const T* X, Index ldx, T* Y, Index ldy, const T* bias,
                    const T* act) {
  constexpr int kLanes = RegisterLanes<T>();
  Index r = 0;
  for (; r + kTileVectors * kLanes <= m; r += kTileVectors * kLanes)
    Tile<T, kTileVectors, C, E>(A + r, m, k, X, ldx, Y + r, ldy, bias + (bias ? r : 0), act + (act ? r : 0));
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
  constexpr int kLanes = RegisterLanes<T>();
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
  constexpr int kLanes = RegisterLanes<T>();
  Index r = 0;
  for (; r + kTileVectors * kLanes <= m; r += kTileVectors * kLanes)
    OuterRows<T, kTileVectors>(Y + r, ldy, X, k, ldx, n, G + r, m);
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
  constexpr int kLanes = RegisterLanes<T>();
  constexpr int kUnroll = TanhGroup<T>();
  Index i = 0;
  for (; i + kUnroll * kLanes <= count; i += kUnroll * kLanes) {
    V v[kUnroll];
    for (int u = 0; u < kUnroll; ++u) v[u] = Load(x + i + u * kLanes);
    TanhInPlace<T, kUnroll>(v);
    for (int u = 0; u < kUnroll; ++u) Store(x + i + u * kLanes, v[u]);
  }
  for (; i + kLanes <= count; i += kLanes) {
    V v = Load(x + i);
    TanhInPlace<T, 1>(&v);
    Store(x + i, v);
  }
  if (i < count) {
    T tail[kLanes] = {};
    std::memcpy(tail, x + i, sizeof(T) * size_t(count - i));
    V v = Load(tail);
    TanhInPlace<T, 1>(&v);
    Store(tail, v);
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
