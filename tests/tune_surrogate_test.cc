// The refinement's surrogate: a cubic RBF with a linear tail.
#include "ringtune/tune/surrogate.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace ringtune
