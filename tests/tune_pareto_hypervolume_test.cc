// Tests of tune/pareto.h's exact hypervolume, hypervolume improvement and exclusive
// contributions, against naive reference implementations.
#include "ringtune/config/errors.h"
#include "ringtune/tune/pareto.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "tests/tune_pareto_points.h"

namespace ringtune {
namespace {

// ---------------------------------------------------------------------------------------------
// Reference implementations, deliberately naive.

// Inclusion-exclusion over all non-empty subsets: exact, O(2^n * n * d).
double HypervolumeInclusionExclusion(const Points& points, const Vec& ref) {
  Points used;
  for (const Vec& p : points) {
    bool ok = true;
    for (std::size_t i = 0; i < ref.size(); ++i) ok = ok && p[i] < ref[i];
    if (ok) used.push_back(p);
  }
  const std::size_t n = used.size();
  double total = 0.0;
  for (unsigned long mask = 1; mask < (1UL << n); ++mask) {
    Vec corner(ref.size(), -kInfD);
    int bits = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (mask & (1UL << j)) {
        ++bits;
        for (std::size_t i = 0; i < ref.size(); ++i) corner[i] = std::max(corner[i], used[j][i]);
      }
    }
    double vol = 1.0;
    for (std::size_t i = 0; i < ref.size(); ++i) vol *= ref[i] - corner[i];
    total += (bits % 2 == 1) ? vol : -vol;
  }
  return total;
}

// Coordinate-compressed grid: every cell between consecutive distinct coordinates is either
// fully dominated or not. Exact, O(n^d * n * d); independent of inclusion-exclusion.
double HypervolumeGrid(const Points& points, const Vec& ref) {
  const std::size_t d = ref.size();
  Points used;
  for (const Vec& p : points) {
    bool ok = true;
    for (std::size_t i = 0; i < d; ++i) ok = ok && p[i] < ref[i];
    if (ok) used.push_back(p);
  }
  if (used.empty()) return 0.0;
  std::vector<Vec> axes(d);
  for (std::size_t i = 0; i < d; ++i) {
    for (const Vec& p : used) axes[i].push_back(p[i]);
    axes[i].push_back(ref[i]);
    std::sort(axes[i].begin(), axes[i].end());
    axes[i].erase(std::unique(axes[i].begin(), axes[i].end()), axes[i].end());
  }
  std::vector<std::size_t> idx(d, 0);
  double total = 0.0;
  while (true) {
    bool valid = true;
    for (std::size_t i = 0; i < d; ++i) valid = valid && idx[i] + 1 < axes[i].size();
    if (valid) {
      bool covered = false;
      for (const Vec& p : used) {
        bool dom = true;
        for (std::size_t i = 0; i < d && dom; ++i) dom = p[i] <= axes[i][idx[i]];
        if (dom) {
          covered = true;
          break;
        }
      }
      if (covered) {
        double vol = 1.0;
        for (std::size_t i = 0; i < d; ++i) vol *= axes[i][idx[i] + 1] - axes[i][idx[i]];
        total += vol;
      }
    }
    std::size_t i = 0;
    while (i < d && ++idx[i] >= axes[i].size()) idx[i++] = 0;
    if (i == d) break;
  }
  return total;
}

// ---------------------------------------------------------------------------------------------
// Hypervolume

TEST(ParetoHypervolumeTest, OneAndTwoDimensionsByHand) {
  EXPECT_DOUBLE_EQ(Hypervolume({{3}, {1}, {2}}, {4}), 3.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 3}, {2, 2}, {3, 1}}, {4, 4}), 6.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{3, 1}, {1, 3}, {2, 2}}, {4, 4}), 6.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 1}}, {3, 5}), 8.0);
  EXPECT_EQ(Hypervolume({}, {1, 1}), 0.0);
}

TEST(ParetoHypervolumeTest, ThreeDimensionsByHand) {
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 2, 3}}, {4, 4, 4}), 3.0 * 2.0 * 1.0);
  // a = (1,2,3): 6, b = (2,1,2): 12, a^b = (2,2,3): 4 -> 14.
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 2, 3}, {2, 1, 2}}, {4, 4, 4}), 14.0);
  // Three pairwise-overlapping boxes, ref 3, by inclusion-exclusion:
  //   a=(1,1,0): 2*2*3=12, b=(1,0,1): 2*3*2=12, c=(0,1,1): 3*2*2=12,
  //   ab=(1,1,1): 8, ac=(1,1,1): 8, bc=(1,1,1): 8, abc=(1,1,1): 8 -> 36 - 24 + 8 = 20.
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 1, 0}, {1, 0, 1}, {0, 1, 1}}, {3, 3, 3}), 20.0);
}

TEST(ParetoHypervolumeTest, FourDimensionsByHand) {
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 2, 3, 0}}, {4, 4, 4, 2}), 3.0 * 2.0 * 1.0 * 2.0);
  // a=(1,2,3,1): 18, b=(2,1,1,3): 18, c=(3,3,0,0): 16; ab=(2,2,3,3): 4, ac=(3,3,3,1): 3,
  // bc=(3,3,1,3): 3, abc=(3,3,3,3): 1 -> 52 - 10 + 1 = 43.
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 2, 3, 1}, {2, 1, 1, 3}, {3, 3, 0, 0}}, {4, 4, 4, 4}), 43.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 2, 3, 1}, {2, 1, 1, 3}}, {4, 4, 4, 4}), 32.0);
}

TEST(ParetoHypervolumeTest, PointsOutsideReferenceIgnored) {
  // (4, 0) touches the reference in f1, (0, 5) exceeds it in f2, (NaN, 0) is unusable: they
  // must add nothing (an unfiltered sweep would use negative widths ref - p and corrupt the
  // staircase).
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 3}, {2, 2}, {3, 1}, {4, 0}, {0, 5}, {kNaN, 0}}, {4, 4}),
                   6.0);
  EXPECT_EQ(Hypervolume({{4, 4}, {5, 0}}, {4, 4}), 0.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 2, 3}, {0, 0, 4}}, {4, 4, 4}), 6.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 2, 3, 1}, {0, 0, 0, 4}, {0, 9, 0, 0}}, {4, 4, 4, 4}), 18.0);
  EXPECT_EQ(Hypervolume({{1}, {2}}, {0.5}), 0.0);
}

TEST(ParetoHypervolumeTest, DuplicatesAndDominatedPointsAddNothing) {
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 3}, {1, 3}, {2, 2}, {2, 2}, {3, 1}, {3, 3}}, {4, 4}), 6.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 2, 3}, {2, 1, 2}, {1, 2, 3}, {2, 1, 2}, {3, 3, 3}},
                               {4, 4, 4}),
                   14.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 2, 3, 1}, {2, 1, 1, 3}, {3, 3, 0, 0}, {3, 3, 0, 0},
                                {1, 2, 3, 1}, {3, 3, 3, 3}},
                               {4, 4, 4, 4}),
                   43.0);
  // Same point many times: exactly one box.
  EXPECT_DOUBLE_EQ(Hypervolume(Points(50, Vec{1, 1, 1, 1}), {2, 3, 4, 5}), 24.0);
}

TEST(ParetoHypervolumeTest, ZdtFrontsSampled) {
  // With ref (1, 1) a front f2 = g(f1) on [0, 1] (g decreasing from 1 to 0) dominates
  // {f2 >= g(f1)}, of area 1 - integral_0^1 g. ZDT1, g = 1 - sqrt(f1): 1 - 1/3 = 2/3.
  // ZDT2, g = 1 - f1^2: 1 - 2/3 = 1/3. A finite sample's staircase lies strictly below the
  // front, by about 1 / (2n); the end points (0, 1) and (1, 0) touch the reference and add 0.
  const int n = 1000;
  Points zdt1, zdt2;
  for (int i = 0; i < n; ++i) {
    const double f1 = static_cast<double>(i) / (n - 1);
    zdt1.push_back({f1, 1.0 - std::sqrt(f1)});
    zdt2.push_back({f1, 1.0 - f1 * f1});
  }
  const double hv1 = Hypervolume(zdt1, {1.0, 1.0});
  EXPECT_LT(hv1, 2.0 / 3.0);
  EXPECT_GT(hv1, 2.0 / 3.0 - 1e-3);
  const double hv2 = Hypervolume(zdt2, {1.0, 1.0});
  EXPECT_LT(hv2, 1.0 / 3.0);
  EXPECT_GT(hv2, 1.0 / 3.0 - 1e-3);
}

TEST(ParetoHypervolumeTest, RandomSmallSetsMatchInclusionExclusion) {
  std::mt19937 rng(777u);
  std::uniform_real_distribution<double> real(0.0, 1.0);
  std::uniform_int_distribution<int> coarse(0, 4);
  std::uniform_int_distribution<int> count(1, 10);
  for (int d = 1; d <= 4; ++d) {
    for (int trial = 0; trial < 200; ++trial) {
      const int n = count(rng);
      Points pts;
      for (int j = 0; j < n; ++j) {
        Vec p(static_cast<std::size_t>(d));
        // Alternate continuous and coarse-grid coordinates: the grid makes ties frequent.
        for (double& v : p) v = (trial % 2 == 0) ? real(rng) : 0.25 * coarse(rng);
        pts.push_back(p);
      }
      const Vec ref(static_cast<std::size_t>(d), 1.0);
      const double exact = HypervolumeInclusionExclusion(pts, ref);
      EXPECT_NEAR(Hypervolume(pts, ref), exact, 1e-12) << "d=" << d << " trial=" << trial;
    }
  }
}

TEST(ParetoHypervolumeTest, RandomLargerSetsMatchGrid) {
  std::mt19937 rng(4242u);
  std::uniform_real_distribution<double> real(0.0, 1.0);
  const std::vector<std::pair<int, int>> cases = {{3, 40}, {4, 18}};  // (d, n)
  for (const auto& c : cases) {
    for (int trial = 0; trial < 5; ++trial) {
      Points pts;
      for (int j = 0; j < c.second; ++j) {
        // Points near the simplex sum = 1 so that most are non-dominated.
        Vec p(static_cast<std::size_t>(c.first));
        double s = 0.0;
        for (double& v : p) s += (v = real(rng) + 1e-3);
        for (double& v : p) v = v / s + 0.05 * real(rng);
        pts.push_back(p);
      }
      const Vec ref(static_cast<std::size_t>(c.first), 1.1);
      EXPECT_NEAR(Hypervolume(pts, ref), HypervolumeGrid(pts, ref), 1e-12)
          << "d=" << c.first << " trial=" << trial;
    }
  }
}

TEST(ParetoHypervolumeTest, LowerDimensionEmbeddingsAgree) {
  // A constant extra coordinate at 0 with ref 1 leaves the volume unchanged: checks 3D against
  // 2D and 4D against 3D on sets too large for brute force.
  std::mt19937 rng(99u);
  std::uniform_real_distribution<double> real(0.0, 1.0);
  Points p2, p3, p3e, p4;
  for (int j = 0; j < 500; ++j) {
    const double a = real(rng), b = real(rng), c = real(rng);
    p2.push_back({a, 1.0 - a + 0.1 * b});
    p3e.push_back({a, 1.0 - a + 0.1 * b, 0.0});
    const double s = a + b + c + 1e-9;
    p3.push_back({a / s, b / s, c / s});
    p4.push_back({a / s, b / s, c / s, 0.0});
  }
  EXPECT_NEAR(Hypervolume(p3e, {1.2, 1.2, 1.0}), Hypervolume(p2, {1.2, 1.2}), 1e-12);
  EXPECT_NEAR(Hypervolume(p4, {1, 1, 1, 1}), Hypervolume(p3, {1, 1, 1}), 1e-12);
}

TEST(ParetoHypervolumeTest, PermutationGivesIdenticalBits) {
  std::mt19937 rng(5u);
  std::uniform_real_distribution<double> real(0.0, 1.0);
  for (int d = 2; d <= 4; ++d) {
    Points pts;
    for (int j = 0; j < 300; ++j) {
      Vec p(static_cast<std::size_t>(d));
      double s = 0.0;
      for (double& v : p) s += (v = real(rng));
      for (double& v : p) v /= s;
      pts.push_back(p);
    }
    const Vec ref(static_cast<std::size_t>(d), 1.0);
    const double hv = Hypervolume(pts, ref);
    for (int trial = 0; trial < 3; ++trial) {
      std::shuffle(pts.begin(), pts.end(), rng);
      EXPECT_EQ(Hypervolume(pts, ref), hv) << "d=" << d;
    }
  }
}

TEST(ParetoHypervolumeTest, ManyPointsOnSpheresMatchMonteCarlo) {
  // n = 2000 mutually non-dominated points on the unit sphere in the positive orthant, ref 1.
  // The exact value must lie below that of the continuous front (the part of [0,1]^d outside
  // the unit ball) and agree with a seeded Monte-Carlo estimate (standard error < 0.004, the
  // tolerance is 0.015). The run time is recorded as a test property.
  std::mt19937 rng(31u);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double pi = std::acos(-1.0);
  for (int d = 3; d <= 4; ++d) {
    const std::size_t du = static_cast<std::size_t>(d);
    Points pts;
    for (int j = 0; j < 2000; ++j) {
      Vec p(du);
      double s = 0.0;
      for (double& v : p) {
        v = std::fabs(gauss(rng));
        s += v * v;
      }
      for (double& v : p) v /= std::sqrt(s);
      pts.push_back(p);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const double hv = Hypervolume(pts, Vec(du, 1.0));
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    RecordProperty("hv" + std::to_string(d) + "d_2000_ms", std::to_string(ms));

    const double ball = (d == 3) ? 4.0 / 3.0 * pi : pi * pi / 2.0;
    EXPECT_LT(hv, 1.0 - ball / std::pow(2.0, d));

    const int samples = 20000;
    int hits = 0;
    Vec u(du);
    for (int k = 0; k < samples; ++k) {
      for (double& v : u) v = unit(rng);
      for (const Vec& p : pts) {
        bool dom = true;
        for (std::size_t i = 0; i < du && dom; ++i) dom = p[i] <= u[i];
        if (dom) {
          ++hits;
          break;
        }
      }
    }
    EXPECT_NEAR(hv, static_cast<double>(hits) / samples, 0.015) << "d=" << d;
  }
}

TEST(ParetoHypervolumeTest, InvalidArgumentsThrow) {
  EXPECT_THROW(Hypervolume({{1, 1, 1, 1, 1}}, {2, 2, 2, 2, 2}), InvalidArgument);
  EXPECT_THROW(Hypervolume({}, {}), InvalidArgument);
  EXPECT_THROW(Hypervolume({{1, 1}}, {2, 2, 2}), InvalidArgument);
  EXPECT_THROW(Hypervolume({{1, 1}}, {2, kNaN}), InvalidArgument);
  EXPECT_THROW(Hypervolume({{1, 1}}, {2, kInfD}), InvalidArgument);
  EXPECT_THROW(Hypervolume({{-kInfD, 1}}, {2, 2}), InvalidArgument);
}

// ---------------------------------------------------------------------------------------------
// Hypervolume improvement and exclusive contributions

TEST(ParetoImprovementTest, ByHandAndZeroWhereNothingIsAdded) {
  // Front {(1,3), (3,1)} in ref (4,4): 6 - 1 = 5. Adding (2,2) adds the unit square [2,3]^2.
  EXPECT_DOUBLE_EQ(HypervolumeImprovement({{1, 3}, {3, 1}}, {2, 2}, {4, 4}), 1.0);
  // Into an empty set: the whole box [p, ref].
  EXPECT_DOUBLE_EQ(HypervolumeImprovement({}, {1, 2, 3}, {4, 4, 4}), 3.0 * 2.0 * 1.0);
  // Dominated, equal, and outside the box (touching it counts as outside): nothing.
  EXPECT_EQ(HypervolumeImprovement({{1, 1}}, {2, 2}, {4, 4}), 0.0);
  EXPECT_EQ(HypervolumeImprovement({{1, 1}}, {1, 1}, {4, 4}), 0.0);
  EXPECT_EQ(HypervolumeImprovement({{1, 3}}, {4, 0}, {4, 4}), 0.0);
  EXPECT_EQ(HypervolumeImprovement({{1, 3}}, {kNaN, 0}, {4, 4}), 0.0);
  // Unused front points (outside the box) do not hide anything.
  EXPECT_DOUBLE_EQ(HypervolumeImprovement({{0, 5}, {5, 0}}, {1, 1}, {4, 4}), 9.0);
  EXPECT_THROW(HypervolumeImprovement({{1, 1}}, {1, 1, 1}, {4, 4}), InvalidArgument);
  EXPECT_THROW(HypervolumeImprovement({{1, 1, 1}}, {1, 1}, {4, 4}), InvalidArgument);
}

TEST(ParetoImprovementTest, EqualsTheDifferenceOfTwoHypervolumesInTwoToFourDimensions) {
  std::mt19937 rng(77u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int m = 2; m <= 4; ++m) {
    const std::vector<double> ref(m, 1.1);
    for (int trial = 0; trial < 60; ++trial) {
      // Points near the simplex sum(f) = 1 (many mutually non-dominated), some dominated,
      // some outside the box; candidates anywhere.
      std::vector<std::vector<double>> pts;
      const int n = 1 + trial % 40;
      for (int k = 0; k < n; ++k) {
        std::vector<double> p(m);
        double s = 0.0;
        for (double& v : p) s += (v = u(rng));
        for (double& v : p) v = v / s * (0.8 + 0.6 * u(rng));
        if (k % 7 == 3) p[0] = 1.3;
        pts.push_back(p);
      }
      std::vector<double> c(m);
      for (double& v : c) v = 1.2 * u(rng);
      std::vector<std::vector<double>> with = pts;
      with.push_back(c);
      const double expected = Hypervolume(with, ref) - Hypervolume(pts, ref);
      const double got = HypervolumeImprovement(pts, c, ref);
      EXPECT_NEAR(got, expected, 1e-12) << "m = " << m << ", trial " << trial;
      EXPECT_GE(got, 0.0);
    }
  }
}

TEST(ParetoImprovementTest, ExclusiveContributionsAreTheHypervolumeEachPointAloneAdds) {
  std::mt19937 rng(5u);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  for (int m = 2; m <= 4; ++m) {
    const std::vector<double> ref(m, 1.1);
    std::vector<std::vector<double>> pts;
    for (int k = 0; k < 50; ++k) {
      std::vector<double> p(m);
      double s = 0.0;
      for (double& v : p) s += (v = u(rng));
      for (double& v : p) v /= s;
      pts.push_back(p);
    }
    pts.push_back(pts[3]);  // an equal pair: each contributes 0
    pts.push_back({});
    for (int i = 0; i < m; ++i) pts.back().push_back(pts[4][i] + 0.01);  // dominated by pts[4]
    const std::vector<double> c = ExclusiveContributions(pts, ref);
    ASSERT_EQ(c.size(), pts.size());
    const double all = Hypervolume(pts, ref);
    for (size_t k = 0; k < pts.size(); ++k) {
      std::vector<std::vector<double>> others = pts;
      others.erase(others.begin() + static_cast<long>(k));
      EXPECT_NEAR(c[k], all - Hypervolume(others, ref), 1e-12) << "m = " << m << ", k = " << k;
    }
    EXPECT_EQ(c[3], 0.0);
    EXPECT_EQ(c[pts.size() - 2], 0.0);
    EXPECT_EQ(c.back(), 0.0);
  }
}

/// HypervolumeImprovement() by the definition's steps with the all-pairs filter: the points
/// projected onto [p, ref], the non-dominated projections kept once each (by sum, then
/// lexicographic), and the box less their hypervolume.
double ImprovementByAllPairs(const std::vector<std::vector<double>>& pts,
                             const std::vector<double>& p, const std::vector<double>& ref) {
  const size_t d = ref.size();
  for (size_t i = 0; i < d; ++i) {
    if (!(p[i] < ref[i])) return 0.0;
  }
  std::vector<std::vector<double>> projected;
  for (const std::vector<double>& q : pts) {
    bool used = true, covers = true;
    std::vector<double> m(d);
    for (size_t i = 0; i < d; ++i) {
      used = used && q[i] < ref[i];
      covers = covers && q[i] <= p[i];
      m[i] = std::max(p[i], q[i]);
    }
    if (!used) continue;
    if (covers) return 0.0;
    projected.push_back(m);
  }
  std::sort(projected.begin(), projected.end(), [](const auto& a, const auto& b) {
    double sa = 0.0, sb = 0.0;
    for (double v : a) sa += v;
    for (double v : b) sb += v;
    return sa != sb ? sa < sb : a < b;
  });
  std::vector<std::vector<double>> kept;
  for (const std::vector<double>& a : projected) {
    bool dominated = false;
    for (const std::vector<double>& k : kept) {
      bool le = true;
      for (size_t i = 0; i < d; ++i) le = le && k[i] <= a[i];
      dominated = dominated || le;
    }
    if (!dominated) kept.push_back(a);
  }
  double box = 1.0;
  for (size_t i = 0; i < d; ++i) box *= ref[i] - p[i];
  return std::max(0.0, box - Hypervolume(kept, ref));
}

// The improvement (and so every exclusive contribution) is the all-pairs definition's bits, in
// three objectives too, where the dominated projections are found by a staircase: fronts with
// exact duplicates, equal coordinates (a coarse grid), dominated and outside points.
TEST(ParetoImprovementTest, TheSameBitsAsTheAllPairsFilter) {
  std::mt19937 rng(19u);
  std::uniform_int_distribution<int> grid(0, 12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long compared = 0, positive = 0;
  for (int m = 2; m <= 4; ++m) {
    const std::vector<double> ref(m, 1.1);
    for (int trial = 0; trial < 80; ++trial) {
      std::vector<std::vector<double>> pts;
      const int n = 5 + trial % 60;
      for (int k = 0; k < n; ++k) {
        std::vector<double> q(m);
        for (double& v : q) v = trial % 2 == 0 ? grid(rng) / 10.0 : 1.15 * u(rng);
        pts.push_back(q);
        if (k % 9 == 4) pts.push_back(q);  // an exact duplicate
      }
      const std::vector<double> c = ExclusiveContributions(pts, ref);
      for (size_t k = 0; k < pts.size(); ++k) {
        std::vector<std::vector<double>> others = pts;
        others.erase(others.begin() + static_cast<long>(k));
        EXPECT_EQ(c[k], ImprovementByAllPairs(others, pts[k], ref)) << m << " " << trial;
        positive += c[k] > 0.0 ? 1 : 0;
      }
      std::vector<double> p(m);
      for (double& v : p) v = u(rng);
      EXPECT_EQ(HypervolumeImprovement(pts, p, ref), ImprovementByAllPairs(pts, p, ref));
      compared += static_cast<long>(pts.size()) + 1;
    }
  }
  EXPECT_GT(positive, compared / 20);
}

}  // namespace
}  // namespace ringtune
