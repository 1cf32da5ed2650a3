// The refinement's surrogate: a cubic RBF with a linear tail.
#include "tuner/tune/surrogate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace ringtune {
namespace {

std::vector<std::vector<double>> RandomPoints(std::mt19937& rng, int n, int d) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::vector<double>> x(n, std::vector<double>(d));
  for (auto& p : x) {
    for (double& v : p) v = u(rng);
  }
  return x;
}

double Smooth(const std::vector<double>& x, int j) {
  double s = 0.0;
  for (size_t i = 0; i < x.size(); ++i) s += std::sin(1.5 * x[i] + j) * (1.0 + 0.3 * i);
  return s;
}

/// The plain elimination the fit's blocked one must equal bit for bit: the system of
/// surrogate.cc's Solve (cubic RBF, linear tail, the identity's first `probes` columns after
/// the outputs), eliminated one pivot column at a time over the whole trailing matrix, then
/// back-substituted one row at a time. Returns the (n + d + 1) x (m + probes) solution,
/// row-major (empty if a pivot is too small).
std::vector<double> PlainSolve(const std::vector<std::vector<double>>& x,
                               const std::vector<std::vector<double>>& y, int probes) {
  const int n = static_cast<int>(x.size()), d = static_cast<int>(x[0].size());
  const int m = static_cast<int>(y[0].size()), size = n + d + 1, cols = size + m + probes;
  std::vector<double> a(static_cast<size_t>(size) * cols, 0.0);
  auto at = [&](int r, int c) -> double& { return a[static_cast<size_t>(r) * cols + c]; };
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      double s = 0.0;
      for (int i = 0; i < d; ++i) s += (x[r][i] - x[c][i]) * (x[r][i] - x[c][i]);
      const double dist = std::sqrt(s);
      at(r, c) = dist * dist * dist;
    }
    at(r, n) = 1.0;
    at(n, r) = 1.0;
    for (int i = 0; i < d; ++i) at(r, n + 1 + i) = at(n + 1 + i, r) = x[r][i];
    for (int j = 0; j < m; ++j) at(r, size + j) = y[r][j];
    if (r < probes) at(r, size + m + r) = 1.0;
  }
  double scale = 0.0;
  for (int r = 0; r < size; ++r) {
    for (int c = 0; c < size + m; ++c) scale = std::fmax(scale, std::fabs(at(r, c)));
  }
  for (int c = 0; c < size; ++c) {
    int pivot = c;
    for (int r = c + 1; r < size; ++r) {
      if (std::fabs(at(r, c)) > std::fabs(at(pivot, c))) pivot = r;
    }
    if (!(std::fabs(at(pivot, c)) > 1e-13 * scale)) return {};
    for (int k = c; k < cols && pivot != c; ++k) std::swap(at(c, k), at(pivot, k));
    const double inv = 1.0 / at(c, c);
    for (int r = c + 1; r < size; ++r) {
      const double f = at(r, c) * inv;
      if (f == 0.0) continue;
      for (int k = c; k < cols; ++k) at(r, k) -= f * at(c, k);
    }
  }
  const int rhs = m + probes;
  std::vector<double> sol(static_cast<size_t>(size) * rhs);
  for (int r = size - 1; r >= 0; --r) {
    for (int j = 0; j < rhs; ++j) {
      double v = at(r, size + j);
      for (int k = r + 1; k < size; ++k) v -= at(r, k) * sol[static_cast<size_t>(k) * rhs + j];
      sol[static_cast<size_t>(r) * rhs + j] = v / at(r, r);
    }
  }
  return sol;
}

TEST(RbfSurrogate, InterpolatesItsPointsInEveryOutput) {
  std::mt19937 rng(3u);
  const auto x = RandomPoints(rng, 120, 5);
  std::vector<std::vector<double>> y;
  for (const auto& p : x) y.push_back({Smooth(p, 0), Smooth(p, 1), Smooth(p, 2), Smooth(p, 3)});
  RbfSurrogate s;
  ASSERT_TRUE(s.Fit(x, y));
  EXPECT_EQ(s.dimension(), 5);
  EXPECT_EQ(s.outputs(), 4);
  for (size_t k = 0; k < x.size(); ++k) {
    const std::vector<double> f = s.Predict(x[k]);
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(f[j], y[k][j], 1e-8) << "point " << k << " output " << j;
  }
}

TEST(RbfSurrogate, ReproducesLinearFunctionsAndPredictsSmoothOnesBetweenItsPoints) {
  std::mt19937 rng(11u);
  const auto x = RandomPoints(rng, 200, 3);
  std::vector<std::vector<double>> y;
  auto linear = [](const std::vector<double>& p) { return 2.0 - 3.0 * p[0] + 0.5 * p[1] + p[2]; };
  for (const auto& p : x) y.push_back({linear(p), Smooth(p, 0)});
  RbfSurrogate s;
  ASSERT_TRUE(s.Fit(x, y));
  double worst_smooth = 0.0;
  for (const auto& p : RandomPoints(rng, 100, 3)) {
    const std::vector<double> f = s.Predict(p);
    EXPECT_NEAR(f[0], linear(p), 1e-8);
    worst_smooth = std::max(worst_smooth, std::fabs(f[1] - Smooth(p, 0)));
  }
  // The smooth output varies by about 4 over the cube; 200 points place it within 1 %.
  EXPECT_LT(worst_smooth, 0.04);
}

TEST(RbfSurrogate, RefusesWhatItCannotFitAndStaysEmpty) {
  std::mt19937 rng(1u);
  RbfSurrogate s;
  auto x = RandomPoints(rng, 4, 3);  // fewer than d + 2 = 5 points
  std::vector<std::vector<double>> y(4, {1.0});
  EXPECT_FALSE(s.Fit(x, y));
  EXPECT_TRUE(s.empty());
  x = RandomPoints(rng, 10, 3);
  y.assign(10, {1.0});
  x[7] = x[2];  // a repeated point: singular
  EXPECT_FALSE(s.Fit(x, y));
  x = RandomPoints(rng, 10, 3);
  y[4][0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(s.Fit(x, y));
  y[4][0] = 1.0;
  y.pop_back();  // sizes disagree
  EXPECT_FALSE(s.Fit(x, y));
  y.push_back({1.0});
  EXPECT_TRUE(s.Fit(x, y));
  EXPECT_NEAR(s.Predict(x[0])[0], 1.0, 1e-12);
}

TEST(RbfSurrogate, TheSameDataGiveTheSameBits) {
  std::mt19937 rng(9u);
  const auto x = RandomPoints(rng, 80, 5);
  std::vector<std::vector<double>> y;
  for (const auto& p : x) y.push_back({Smooth(p, 0), Smooth(p, 2)});
  RbfSurrogate a, b;
  ASSERT_TRUE(a.Fit(x, y));
  ASSERT_TRUE(b.Fit(x, y));
  const std::vector<double> p{0.3, 0.1, 0.9, 0.5, 0.77};
  EXPECT_EQ(a.Predict(p), b.Predict(p));
}


TEST(RbfSurrogate, TheBlockedEliminationGivesThePlainOnesBits) {
  // 150 points: 156 unknowns, so many panels of 8 and a partial last one. Predict() sums the
  // tail and then the RBF terms, so the same weights give the same bits.
  std::mt19937 rng(11u);
  const auto x = RandomPoints(rng, 150, 5);
  std::vector<std::vector<double>> y;
  for (const auto& p : x) y.push_back({Smooth(p, 0), std::exp(Smooth(p, 1))});
  const std::vector<double> sol = PlainSolve(x, y, 0);
  ASSERT_FALSE(sol.empty());
  RbfSurrogate s;
  ASSERT_TRUE(s.Fit(x, y));
  const auto probes = RandomPoints(rng, 20, 5);
  for (const auto& q : probes) {
    const std::vector<double> f = s.Predict(q);
    for (int j = 0; j < 2; ++j) {
      double v = sol[static_cast<size_t>(150) * 2 + j];
      for (int i = 0; i < 5; ++i) v += sol[static_cast<size_t>(151 + i) * 2 + j] * q[i];
      for (int k = 0; k < 150; ++k) {
        double d2 = 0.0;
        for (int i = 0; i < 5; ++i) d2 += (q[i] - x[k][i]) * (q[i] - x[k][i]);
        const double r = std::sqrt(d2);
        v += sol[static_cast<size_t>(k) * 2 + j] * (r * r * r);
      }
      EXPECT_EQ(f[j], v) << "output " << j;  // bit for bit, not near
    }
  }
  // The leave-one-out error's inverse diagonal comes from the same elimination.
  const std::vector<double> with_probes = PlainSolve(x, y, 40);
  ASSERT_FALSE(with_probes.empty());
  double total = 0.0;
  for (int j = 0; j < 2; ++j) {
    double mean = 0.0;
    for (int k = 0; k < 40; ++k) mean += y[k][j];
    mean /= 40.0;
    double variance = 0.0, squared = 0.0;
    for (int k = 0; k < 40; ++k) {
      variance += (y[k][j] - mean) * (y[k][j] - mean);
      const double e = with_probes[static_cast<size_t>(k) * 42 + j] /
                       with_probes[static_cast<size_t>(k) * 42 + 2 + k];
      squared += e * e;
    }
    total += squared / std::fmax(variance, 1e-300);
  }
  EXPECT_EQ(RbfSurrogate::LeaveOneOutError(x, y, {}, 40), total);
}

TEST(RbfSurrogate, ScalesStretchTheDistanceAndPredictTakesUnscaledPoints) {
  // A fit over scales w is the plain fit of the points w_i x_i, asked at w_i p_i.
  std::mt19937 rng(5u);
  const auto x = RandomPoints(rng, 40, 3);
  std::vector<std::vector<double>> y, xw;
  const std::vector<double> w{0.5, 4.0, 1.0};
  for (const auto& p : x) {
    y.push_back({Smooth(p, 1)});
    xw.push_back({w[0] * p[0], w[1] * p[1], w[2] * p[2]});
  }
  RbfSurrogate scaled, plain;
  ASSERT_TRUE(scaled.Fit(x, y, w));
  ASSERT_TRUE(plain.Fit(xw, y));
  const std::vector<double> p{0.2, 0.6, 0.4};
  EXPECT_NEAR(scaled.Predict(p)[0], plain.Predict({0.1, 2.4, 0.4})[0], 1e-9);
  RbfSurrogate isotropic;
  ASSERT_TRUE(isotropic.Fit(x, y));
  EXPECT_GT(std::fabs(scaled.Predict(p)[0] - isotropic.Predict(p)[0]), 1e-6);
  RbfSurrogate bad;
  EXPECT_FALSE(bad.Fit(x, y, {1.0, 0.0, 1.0}));
  EXPECT_FALSE(bad.Fit(x, y, {1.0, 1.0}));
  EXPECT_TRUE(bad.empty());
}

/// The leave-one-out error by its definition: for each of the first `probes` points, refit
/// without it and predict it; per output, the squared misses over the probes' variance.
double RefitLeaveOneOutError(const std::vector<std::vector<double>>& x,
                             const std::vector<std::vector<double>>& y,
                             const std::vector<double>& w, size_t probes) {
  double total = 0.0;
  for (size_t j = 0; j < y.front().size(); ++j) {
    double mean = 0.0;
    for (size_t k = 0; k < probes; ++k) mean += y[k][j];
    mean /= static_cast<double>(probes);
    double variance = 0.0, squared = 0.0;
    for (size_t k = 0; k < probes; ++k) {
      variance += (y[k][j] - mean) * (y[k][j] - mean);
      std::vector<std::vector<double>> xo, yo;
      for (size_t i = 0; i < x.size(); ++i) {
        if (i == k) continue;
        xo.push_back(x[i]);
        yo.push_back(y[i]);
      }
      RbfSurrogate s;
      EXPECT_TRUE(s.Fit(xo, yo, w));
      const double e = s.Predict(x[k])[j] - y[k][j];
      squared += e * e;
    }
    total += squared / variance;
  }
  return total;
}

TEST(RbfSurrogate, LeaveOneOutErrorIsThatOfRefittingWithoutEachPoint) {
  // Rippa's closed form against the definition: refit without point k, predict it.
  std::mt19937 rng(11u);
  const auto x = RandomPoints(rng, 30, 2);
  std::vector<std::vector<double>> y;
  for (const auto& p : x) y.push_back({Smooth(p, 0), std::exp(p[0]) * p[1]});
  const std::vector<double> w{1.0, 3.0};
  const double brute = RefitLeaveOneOutError(x, y, w, x.size());
  const double rippa = RbfSurrogate::LeaveOneOutError(x, y, w);
  EXPECT_NEAR(rippa, brute, 1e-8 * brute);
  EXPECT_GT(rippa, 0.0);
  EXPECT_EQ(RbfSurrogate::LeaveOneOutError(x, y, w, x.size()), rippa);
  EXPECT_EQ(RbfSurrogate::LeaveOneOutError(x, y, w, 1000), rippa);
  // Too few points, or data Fit() refuses: infinity, not a number that could win a search.
  const std::vector<std::vector<double>> few(x.begin(), x.begin() + 4), few_y(y.begin(), y.begin() + 4);
  EXPECT_EQ(RbfSurrogate::LeaveOneOutError(few, few_y, w), std::numeric_limits<double>::infinity());
}

TEST(RbfSurrogate, LeaveOneOutErrorOverTheFirstProbesLeavesOutOnlyThose) {
  // probes = 10: points 0..9 are left out in turn, each from the fit to all 29 others.
  std::mt19937 rng(13u);
  const auto x = RandomPoints(rng, 30, 2);
  std::vector<std::vector<double>> y;
  for (const auto& p : x) y.push_back({Smooth(p, 3)});
  const double probed = RbfSurrogate::LeaveOneOutError(x, y, {}, 10);
  EXPECT_NEAR(probed, RefitLeaveOneOutError(x, y, {}, 10), 1e-8 * probed);
  EXPECT_NE(probed, RbfSurrogate::LeaveOneOutError(x, y, {}));
}

TEST(LearnRbfScales, ShrinksACoordinateTheFunctionIgnoresAndLowersTheError) {
  // f depends sharply on x0 and not at all on x1: the learned scale of x1 must fall below
  // that of x0, and the leave-one-out error must fall from the isotropic one.
  std::mt19937 rng(21u);
  const auto x = RandomPoints(rng, 60, 2);
  std::vector<std::vector<double>> y;
  for (const auto& p : x) y.push_back({std::sin(6.0 * p[0])});
  const std::vector<double> one{1.0, 1.0};
  const std::vector<double> w = LearnRbfScales(x, y, one, {1.0, 0.5, 0.25});
  ASSERT_EQ(w.size(), 2u);
  EXPECT_LT(w[1], w[0]);
  EXPECT_LT(RbfSurrogate::LeaveOneOutError(x, y, w), RbfSurrogate::LeaveOneOutError(x, y, one));
  for (double v : w) {
    EXPECT_GE(v, kMinRbfScale);
    EXPECT_LE(v, kMaxRbfScale);
  }
  // Deterministic, and a start of the wrong size starts from 1.
  EXPECT_EQ(LearnRbfScales(x, y, one, {1.0, 0.5, 0.25}), w);
  EXPECT_EQ(LearnRbfScales(x, y, {}, {1.0, 0.5, 0.25}), w);
}

}  // namespace
}  // namespace ringtune
