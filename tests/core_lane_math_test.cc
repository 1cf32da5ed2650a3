// core/lane_math.h against glibc: <= 2 ulp over the ranges the model uses, on >= 10^6 random
// points per range plus the edges (0, -0, subnormals, the reduction and cut-over boundaries,
// +-inf, NaN, huge arguments). The measured maxima are printed. That every SIMD width computes
// the same bits as this scalar instantiation is checked through the simulator that uses them,
// in eval_batch_width_test.cc (BatchWidths.*: every trajectory compared bit for bit).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "core/lane_math.h"

namespace ringtune {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDenorm = 4.9406564584124654e-324;

/// Distance in units in the last place between two doubles (0 for two NaNs; huge across sign).
double UlpDistance(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return 0.0;
  if (std::isnan(a) || std::isnan(b)) return kInf;
  if (a == b) return 0.0;  // also +0 == -0 (the sign of zero is checked separately)
  auto ordered = [](double x) {
    int64_t i;
    std::memcpy(&i, &x, sizeof i);
    return i < 0 ? std::numeric_limits<int64_t>::min() - i : i;
  };
  const int64_t ia = ordered(a), ib = ordered(b);
  // Same sign here in every case that matters: the difference is exact as an integer.
  if ((ia < 0) != (ib < 0)) return kInf;
  return static_cast<double>(ia > ib ? ia - ib : ib - ia);
}

struct Range {
  double lo, hi;
};

/// Max ulp error of f against ref on n uniform points of r plus the given edges.
template <class F, class G>
double MaxUlp(const char* name, F f, G ref, Range r, long n, const std::vector<double>& edges) {
  std::mt19937_64 gen(12345);
  std::uniform_real_distribution<double> u(r.lo, r.hi);
  double worst = 0.0, at = 0.0;
  auto check = [&](double x) {
    const double e = UlpDistance(f(x), ref(x));
    if (e > worst) worst = e, at = x;
  };
  for (long i = 0; i < n; ++i) check(u(gen));
  check(r.lo);
  check(r.hi);
  for (double x : edges) check(x);
  std::printf("  %-5s [%.6g, %.6g]: max %.0f ulp (at %.17g), %ld points\n", name, r.lo, r.hi, worst,
              at, n + 2 + static_cast<long>(edges.size()));
  return worst;
}

constexpr long kPoints = 1000000;

double Tanh(double x) { return lane::Tanh(x); }
double Exp(double x) { return lane::Exp(x); }
double Sin(double x) { return lane::Sin(x); }
double Cos(double x) { return lane::Cos(x); }

const std::vector<double>& CommonEdges() {
  static const std::vector<double> e = {0.0,     -0.0,    kDenorm, -kDenorm, 1e-310, -1e-310,
                                        2.2e-308, 1e-300, -1e-300, 1e-20,    -1e-20,  1e-8,
                                        -1e-8,    0.5,    -0.5,    1.0,      -1.0};
  return e;
}

TEST(LaneMath, TanhWithinTwoUlpOfGlibc) {
  std::vector<double> edges = CommonEdges();
  for (double x : {0.625, -0.625, std::nextafter(0.625, 0.0), std::nextafter(-0.625, 0.0), 22.0,
                   -22.0, 19.06, 30.0, 400.0, -400.0, 710.0, 1e300, -1e300})
    edges.push_back(x);
  auto ref = [](double x) { return std::tanh(x); };
  EXPECT_LE(MaxUlp("tanh", Tanh, ref, {-1.0, 1.0}, kPoints, edges), 2.0);
  EXPECT_LE(MaxUlp("tanh", Tanh, ref, {0.55, 0.7}, kPoints, edges), 2.0);  // the cut-over
  EXPECT_LE(MaxUlp("tanh", Tanh, ref, {-25.0, 25.0}, kPoints, edges), 2.0);
  EXPECT_LE(MaxUlp("tanh", Tanh, ref, {-1e-6, 1e-6}, kPoints, edges), 2.0);
  // Exact values at the ends and the sign of zero.
  EXPECT_EQ(Tanh(kInf), 1.0);
  EXPECT_EQ(Tanh(-kInf), -1.0);
  EXPECT_TRUE(std::isnan(Tanh(kNaN)));
  EXPECT_TRUE(std::signbit(Tanh(-0.0)));
  EXPECT_FALSE(std::signbit(Tanh(0.0)));
  EXPECT_EQ(Tanh(kDenorm), kDenorm);
  EXPECT_EQ(Tanh(-kDenorm), -kDenorm);
}

TEST(LaneMath, ExpWithinTwoUlpOfGlibc) {
  std::vector<double> edges = CommonEdges();
  for (double x : {709.78, 709.782712893384, -708.39, -708.4, -745.0, -745.13, -745.14, -746.0,
                   710.0, 1e300, -1e300, 44.0, 1.25})
    edges.push_back(x);
  auto ref = [](double x) { return std::exp(x); };
  EXPECT_LE(MaxUlp("exp", Exp, ref, {-1.0, 1.0}, kPoints, edges), 2.0);
  EXPECT_LE(MaxUlp("exp", Exp, ref, {1.25, 44.0}, kPoints, edges), 2.0);     // tanh's range
  EXPECT_LE(MaxUlp("exp", Exp, ref, {-745.2, 709.78}, kPoints, edges), 2.0);  // all of it
  EXPECT_LE(MaxUlp("exp", Exp, ref, {-745.2, -700.0}, kPoints, edges), 2.0);  // subnormals
  EXPECT_EQ(Exp(kInf), kInf);
  EXPECT_EQ(Exp(-kInf), 0.0);
  EXPECT_EQ(Exp(0.0), 1.0);
  EXPECT_EQ(Exp(-0.0), 1.0);
  EXPECT_EQ(Exp(710.0), kInf);
  EXPECT_EQ(Exp(-746.0), 0.0);
  EXPECT_TRUE(std::isnan(Exp(kNaN)));
}

TEST(LaneMath, SinCosWithinTwoUlpOfGlibc) {
  std::vector<double> edges = CommonEdges();
  for (double x : {M_PI_4, -M_PI_4, M_PI_2, -M_PI_2, M_PI, -M_PI, 2 * M_PI, 1e5, -1e5,
                   1048576.0, -1048576.0, std::nextafter(1048576.0, 2e6), 2e6, 1e22, 1e300,
                   -1e300, 355.0, 103993.0})
    edges.push_back(x);
  auto rs = [](double x) { return std::sin(x); };
  auto rc = [](double x) { return std::cos(x); };
  // Leader angles (chi, gamma, omega t, the S-turn phase) and gust phases 2 pi f t + phase up
  // to long horizons; then the whole reduced range and the glibc fallback beyond it.
  for (Range r : {Range{-M_PI_4, M_PI_4}, Range{-10.0, 10.0}, Range{-2000.0, 2000.0},
                  Range{-1048576.0, 1048576.0}, Range{1048576.0, 1e7}}) {
    EXPECT_LE(MaxUlp("sin", Sin, rs, r, kPoints, edges), 2.0);
    EXPECT_LE(MaxUlp("cos", Cos, rc, r, kPoints, edges), 2.0);
  }
  EXPECT_TRUE(std::signbit(Sin(-0.0)));
  EXPECT_EQ(Sin(kDenorm), kDenorm);
  EXPECT_EQ(Cos(0.0), 1.0);
  EXPECT_EQ(Cos(-0.0), 1.0);
  EXPECT_TRUE(std::isnan(Sin(kInf)));
  EXPECT_TRUE(std::isnan(Cos(-kInf)));
  EXPECT_TRUE(std::isnan(Sin(kNaN)));
  // SinCos gives exactly Sin and Cos.
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (int i = 0; i < 1000; ++i) {
    const double x = u(gen);
    double s, c;
    lane::SinCos(x, &s, &c);
    EXPECT_EQ(s, Sin(x));
    EXPECT_EQ(c, Cos(x));
  }
}

}  // namespace
}  // namespace ringtune
