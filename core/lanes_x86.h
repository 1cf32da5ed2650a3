// SIMD lane types for core/lane_math.h and the batched simulator: GCC vector extensions of
// W doubles. Plain IEEE operations on them compile to the AVX2 / AVX-512 instructions of the
// translation unit's target (-mavx2, -mavx512f -mavx512dq), element for element the same
// operations as on a double, so the lane math is bit-identical to the scalar path.
//
// Include this only from translation units compiled for the target (core/batch_avx2.cc,
// core/batch_avx512.cc and their tests): a 32- or 64-byte vector passed by value in generic
// code would change the ABI. Everything has internal linkage (see lane_math.h).
#pragma once

#include <immintrin.h>

#include <cstdint>
#include <cstring>

#include "core/lane_math.h"

namespace ringtune {
namespace lane {
namespace {

typedef double V4d __attribute__((vector_size(32)));
typedef int64_t V4m __attribute__((vector_size(32)));
typedef uint64_t V4u __attribute__((vector_size(32)));
typedef double V8d __attribute__((vector_size(64)));
typedef int64_t V8m __attribute__((vector_size(64)));
typedef uint64_t V8u __attribute__((vector_size(64)));

template <class D, class M, class U, int W>
struct VectorTraits {
  static constexpr int kWidth = W;
  using Mask = M;
  using Int = U;
  static D Splat(double x) {
    D v;
    for (int j = 0; j < W; ++j) v[j] = x;
    return v;
  }
  static D Select(M m, D a, D b) { return m ? a : b; }
  static bool Any(M m) {
    int64_t acc = 0;
    for (int j = 0; j < W; ++j) acc |= m[j];
    return acc != 0;
  }
  static bool All(M m) {
    int64_t acc = -1;
    for (int j = 0; j < W; ++j) acc &= m[j];
    return acc != 0;
  }
  static M And(M a, M b) { return a & b; }
  static M Or(M a, M b) { return a | b; }
  static M Not(M a) { return ~a; }
  static U AsInt(D x) { return (U)x; }
  static D AsDouble(U i) { return (D)i; }
  static D Abs(D x) { return AsDouble(AsInt(x) & 0x7fffffffffffffffULL); }
  static double Get(D x, int j) { return x[j]; }
  static void Set(D* x, int j, double v) { (*x)[j] = v; }
  static bool GetMask(M m, int j) { return m[j] != 0; }
};

// sqrt is correctly rounded in every form, so the instruction gives the scalar's bits.
#ifdef __AVX__
template <>
struct Traits<V4d> : VectorTraits<V4d, V4m, V4u, 4> {
  static V4d Sqrt(V4d x) { return (V4d)_mm256_sqrt_pd((__m256d)x); }
};
#endif
#ifdef __AVX512F__
template <>
struct Traits<V8d> : VectorTraits<V8d, V8m, V8u, 8> {
  // Two 256-bit halves (GCC 12's _mm512_sqrt_pd trips -Wmaybe-uninitialized); the same bits.
  static V8d Sqrt(V8d x) {
    const V4d lo = (V4d)_mm256_sqrt_pd((__m256d)__builtin_shufflevector(x, x, 0, 1, 2, 3));
    const V4d hi = (V4d)_mm256_sqrt_pd((__m256d)__builtin_shufflevector(x, x, 4, 5, 6, 7));
    return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
  }
};
#endif

}  // namespace
}  // namespace lane
}  // namespace ringtune
