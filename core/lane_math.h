// Deterministic elementary functions, written once over a "lane type" V: a plain double (the
// scalar path) or a SIMD vector of doubles (core/lanes_x86.h, the AVX2 and AVX-512 paths).
//
// Library vector math (libmvec, SLEEF) and scalar libm differ in the last bits, so a result
// computed four lanes at a time would not be the result computed one at a time. These functions
// use only IEEE add, sub, mul, div, comparisons, selects and integer bit operations on the
// representation, in one fixed order: every width computes bit-identical values, at any -O level,
// provided floating-point contraction is off (-ffp-contract=off, the project's setting) and no
// -ffast-math. No FMA is used.
//
//   Exp(x)          |x| any; FreeBSD e_exp.c's reduction x = k ln2 + r and rational kernel;
//                   results below 2^-1022 are scaled in two steps (one rounding).
//   Tanh(x)         |x| < 0.625: Cephes' rational x + x z P(z)/Q(z), z = x^2;
//                   else sign(x) (1 - 2 / (Exp(2|x|) + 1)).
//   SinCos(x)       |x| <= 2^20 (about 1.05e6 rad): Cody-Waite reduction by pi/2 with a three-part
//                   constant (each part has 33 bits, so k * part is exact), a TwoSum keeping the
//                   tail, and FreeBSD's k_sin/k_cos kernels on (hi, lo). Beyond 2^20, and for
//                   inf and NaN, the lane falls back to glibc's scalar sin/cos: the same scalar
//                   call at every width, so still identical across widths.
//
// Accuracy against glibc (tests/core_lane_math_test.cc, >= 10^6 points per range, edges
// included): <= 2 ulp over the ranges the model uses; the test prints the measured maxima.
//
// Everything here has internal linkage (an unnamed namespace): a translation unit compiled with
// -mavx2 or -mavx512f must never lend its copy of an inline function to generic code through
// the linker's choice of one COMDAT copy, or the binary would not run on any x86-64.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace ringtune {
namespace lane {
namespace {

/// The operations the functions need from a lane type. Specialised here for double; the SIMD
/// vector types are specialised in core/lanes_x86.h.
template <class V>
struct Traits;

template <>
struct Traits<double> {
  static constexpr int kWidth = 1;
  using Mask = bool;
  using Int = uint64_t;
  static double Splat(double x) { return x; }
  static double Select(bool m, double a, double b) { return m ? a : b; }
  static bool Any(bool m) { return m; }
  static bool All(bool m) { return m; }
  static bool And(bool a, bool b) { return a && b; }
  static bool Or(bool a, bool b) { return a || b; }
  static bool Not(bool a) { return !a; }
  static uint64_t AsInt(double x) {
    uint64_t i;
    std::memcpy(&i, &x, sizeof i);
    return i;
  }
  static double AsDouble(uint64_t i) {
    double x;
    std::memcpy(&x, &i, sizeof x);
    return x;
  }
  static double Abs(double x) { return std::fabs(x); }
  static double Sqrt(double x) { return std::sqrt(x); }
  static double Get(double x, int) { return x; }
  static void Set(double* x, int, double v) { *x = v; }
  static bool GetMask(bool m, int) { return m; }
};

template <class V>
using MaskOf = typename Traits<V>::Mask;

template <class V>
inline V Select(MaskOf<V> m, V a, V b) {
  return Traits<V>::Select(m, a, b);
}

/// std::max(a, b) exactly: (a < b) ? b : a (NaN in b keeps a).
template <class V>
inline V Max(V a, V b) {
  return Traits<V>::Select(a < b, b, a);
}

/// std::min(a, b) exactly: (b < a) ? b : a.
template <class V>
inline V Min(V a, V b) {
  return Traits<V>::Select(b < a, b, a);
}

template <class V>
inline V Abs(V x) {
  return Traits<V>::Abs(x);
}

// ---- exp ----------------------------------------------------------------------------------

constexpr double kRoundMagic = 0x1.8p52;  // x + this - this rounds |x| < 2^51 to an integer
constexpr double kInvLn2 = 1.44269504088896338700e+00;
constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 33 bits: k * kLn2Hi is exact
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kExpP1 = 1.66666666666666019037e-01;
constexpr double kExpP2 = -2.77777777770155933842e-03;
constexpr double kExpP3 = 6.61375632143793436117e-05;
constexpr double kExpP4 = -1.65339022054652515390e-06;
constexpr double kExpP5 = 4.13813679705723846039e-08;
constexpr double kExpOverflow = 7.09782712893383973096e+02;   // above: +inf
constexpr double kExpUnderflow = -7.45133219101941108420e+02;  // below: 0

template <class V>
inline V Exp(V x) {
  using T = Traits<V>;
  using Int = typename T::Int;
  // Clamp first so that the integer k stays small (NaN passes through to the end).
  const V xc = Select<V>(x > 710.0, T::Splat(710.0), Select<V>(x < -746.0, T::Splat(-746.0), x));
  const V kd = xc * kInvLn2 + kRoundMagic;
  const V k = kd - kRoundMagic;
  const V hi = xc - k * kLn2Hi;
  const V lo = k * kLn2Lo;
  const V r = hi - lo;
  const V rr = r * r;
  const V c = r - rr * (kExpP1 + rr * (kExpP2 + rr * (kExpP3 + rr * (kExpP4 + rr * kExpP5))));
  const V y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
  // y * 2^k in two exact-power factors, each a normal number for k in [-1076, 1024]: the first
  // product is exact, the second rounds once (also into the subnormal range).
  const Int ki = T::AsInt(kd) - T::AsInt(T::Splat(kRoundMagic));  // k, two's complement
  const Int k1 = ((ki + 2048ULL) >> 1) - 1024ULL;
  const Int k2 = ki - k1;
  const V s1 = T::AsDouble((k1 + 1023ULL) << 52);
  const V s2 = T::AsDouble((k2 + 1023ULL) << 52);
  V res = (y * s1) * s2;
  res = Select<V>(x > kExpOverflow, T::Splat(std::numeric_limits<double>::infinity()), res);
  res = Select<V>(x < kExpUnderflow, T::Splat(0.0), res);
  return Select<V>(x != x, x, res);
}

// ---- tanh ---------------------------------------------------------------------------------

constexpr double kTanhP0 = -9.64399179425052238628E-1;
constexpr double kTanhP1 = -9.92877231001918586564E1;
constexpr double kTanhP2 = -1.61468768441708447952E3;
constexpr double kTanhQ0 = 1.12811678491632931402E2;
constexpr double kTanhQ1 = 2.23548839060100448583E3;
constexpr double kTanhQ2 = 4.84406305325125486048E3;
constexpr double kTanhSmall = 0.625;  // below: the rational form

template <class V>
inline V Tanh(V x) {
  using T = Traits<V>;
  const V ax = Abs(x);
  const MaskOf<V> is_small = ax < kTanhSmall;  // false for NaN
  // Each form is computed only if some lane needs it: a lane's value never depends on which
  // forms its neighbours needed, so this saves work without changing a bit.
  V small = T::Splat(0.0), big = T::Splat(0.0);
  if (T::Any(is_small)) {
    const V z = x * x;
    const V p = (kTanhP0 * z + kTanhP1) * z + kTanhP2;
    const V q = ((z + kTanhQ0) * z + kTanhQ1) * z + kTanhQ2;
    small = x + x * ((z * p) / q);
  }
  if (!T::All(is_small)) {
    // Exp(2|x|) = inf gives exactly 1; NaN stays NaN.
    const V e = Exp<V>(ax + ax);
    const V big_abs = 1.0 - 2.0 / (e + 1.0);
    big = Select<V>(x < 0.0, -big_abs, big_abs);
  }
  const V res = Select<V>(is_small, small, big);
  return Select<V>(x == 0.0, x, res);  // keeps the sign of a zero
}

// ---- sin, cos -----------------------------------------------------------------------------

constexpr double kTwoOverPi = 6.36619772367581382433e-01;
constexpr double kPio2_1 = 1.57079632673412561417e+00;  // first 33 bits of pi/2
constexpr double kPio2_2 = 6.07710050630396597660e-11;  // next 33 bits
constexpr double kPio2_3 = 2.02226624871116645580e-21;  // next 33 bits
constexpr double kPio2_3t = 8.47842766036889956997e-32;  // pi/2 - (p1 + p2 + p3)
constexpr double kSinCosMax = 1048576.0;                // 2^20: |k| < 2^20, k * part exact

constexpr double kS1 = -1.66666666666666324348e-01;
constexpr double kS2 = 8.33333333332248946124e-03;
constexpr double kS3 = -1.98412698298579493134e-04;
constexpr double kS4 = 2.75573137070700676789e-06;
constexpr double kS5 = -2.50507602534068634195e-08;
constexpr double kS6 = 1.58969099521155010221e-10;

constexpr double kC1 = 4.16666666666666019037e-02;
constexpr double kC2 = -1.38888888888741095749e-03;
constexpr double kC3 = 2.48015872894767294178e-05;
constexpr double kC4 = -2.75573143513906633035e-07;
constexpr double kC5 = 2.08757232129817482790e-09;
constexpr double kC6 = -1.13596475577881948265e-11;

/// FreeBSD k_sin.c: sin(x + y) for |x| <= ~pi/4, |y| << |x|.
template <class V>
inline V KernelSin(V x, V y) {
  const V z = x * x;
  const V v = z * x;
  const V r = kS2 + z * (kS3 + z * (kS4 + z * (kS5 + z * kS6)));
  return x - ((z * (0.5 * y - v * r) - y) - v * kS1);
}

/// FreeBSD k_cos.c: cos(x + y) for |x| <= ~pi/4, |y| << |x|.
template <class V>
inline V KernelCos(V x, V y) {
  const V z = x * x;
  const V w = z * z;
  const V r = z * (kC1 + z * (kC2 + z * kC3)) + w * w * (kC4 + z * (kC5 + z * kC6));
  const V hz = 0.5 * z;
  const V w1 = 1.0 - hz;
  return w1 + (((1.0 - w1) - hz) + (z * r - x * y));
}

/// sin(x) and cos(x), see the header comment.
template <class V>
inline void SinCos(V x, V* sin_out, V* cos_out) {
  using T = Traits<V>;
  using Int = typename T::Int;
  const MaskOf<V> in_range = Abs(x) <= kSinCosMax;  // false for inf and NaN
  const V xr = Select<V>(in_range, x, T::Splat(0.0));
  const V kd = xr * kTwoOverPi + kRoundMagic;
  const V k = kd - kRoundMagic;
  // r = x - k pi/2 as hi + lo. x - k p1 is exact (Sterbenz; k p1 is exact).
  const V r1 = xr - k * kPio2_1;
  const V w2 = k * kPio2_2;  // exact
  const V s = r1 - w2;       // TwoSum(r1, -w2)
  const V bb = s - r1;
  const V err = (r1 - (s - bb)) + ((-w2) - bb);
  const V tail = err - (k * kPio2_3 + k * kPio2_3t);
  const V hi = s + tail;
  const V lo = (s - hi) + tail;
  const V ks = KernelSin<V>(hi, lo);
  const V kc = KernelCos<V>(hi, lo);
  // Quadrant n = k mod 4: sin = (ks, kc, -ks, -kc)[n], cos = (kc, -ks, -kc, ks)[n].
  const Int n = T::AsInt(kd);
  const MaskOf<V> odd = (n & 1ULL) != 0ULL;
  const MaskOf<V> neg_sin = (n & 2ULL) != 0ULL;
  const MaskOf<V> neg_cos = ((n + 1ULL) & 2ULL) != 0ULL;
  const V sa = Select<V>(odd, kc, ks);
  const V ca = Select<V>(odd, ks, kc);
  V sv = Select<V>(neg_sin, -sa, sa);
  V cv = Select<V>(neg_cos, -ca, ca);
  sv = Select<V>(x == 0.0, x, sv);  // sin(-0) = -0
  if (T::Any(T::Not(in_range))) {
    for (int j = 0; j < T::kWidth; ++j) {
      if (!T::GetMask(in_range, j)) {
        const double xj = T::Get(x, j);
        T::Set(&sv, j, std::sin(xj));
        T::Set(&cv, j, std::cos(xj));
      }
    }
  }
  *sin_out = sv;
  *cos_out = cv;
}

template <class V>
inline V Sin(V x) {
  V s, c;
  SinCos<V>(x, &s, &c);
  return s;
}

template <class V>
inline V Cos(V x) {
  V s, c;
  SinCos<V>(x, &s, &c);
  return c;
}

}  // namespace
}  // namespace lane
}  // namespace ringtune
