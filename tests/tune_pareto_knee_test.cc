// Tests of tune/pareto.h's normalisation, simplex-lattice weights, augmented Chebyshev
// scalarisation and knee rule.
#include "ringtune/tune/tune.h"
#include "ringtune/config/errors.h"
#include "ringtune/tune/pareto.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "tests/tune_pareto_points.h"

namespace ringtune {
namespace {

// ---------------------------------------------------------------------------------------------
// Normalisation

TEST(ParetoNormalizeTest, MapsIdealAndNadirAndHandlesEdgeCases) {
  const Normalization norm{{1.0, -2.0, 5.0}, {3.0, 2.0, 5.0}};
  EXPECT_EQ(Normalize({1.0, -2.0, 5.0}, norm), (Vec{0.0, 0.0, 0.0}));
  EXPECT_EQ(Normalize({3.0, 2.0, 5.0}, norm), (Vec{1.0, 1.0, 0.0}));  // zero width -> 0
  EXPECT_EQ(Normalize({2.0, 0.0, 7.0}, norm), (Vec{0.5, 0.5, 0.0}));
  EXPECT_EQ(Normalize({5.0, -4.0, -1.0}, norm), (Vec{2.0, -0.5, 0.0}));  // no clipping
  const Vec inf_in = Normalize({kInfD, 0.0, 5.0}, norm);
  EXPECT_EQ(inf_in[0], kInfD);
  EXPECT_THROW(Normalize({1.0, 2.0}, norm), InvalidArgument);
  EXPECT_THROW(Normalize({1.0}, Normalization{{1.0}, {0.0}}), InvalidArgument);
  EXPECT_THROW(Normalize({1.0}, Normalization{{1.0}, {kInfD}}), InvalidArgument);
  EXPECT_THROW(Normalize({1.0}, Normalization{{kNaN}, {1.0}}), InvalidArgument);
  EXPECT_THROW(Normalize({1.0}, Normalization{{0.0, 0.0}, {1.0}}), InvalidArgument);
  EXPECT_TRUE(Normalize({}, Normalization{}).empty());
}

TEST(ParetoNormalizeTest, NormalizationOfFront) {
  const Normalization norm = NormalizationOf({{1, 9, 4}, {3, 5, 4}, {2, kNaN, 4}});
  EXPECT_EQ(norm.ideal, (Vec{1, 5, 4}));
  EXPECT_EQ(norm.nadir, (Vec{3, 9, 4}));
  EXPECT_EQ(Normalize({2, 7, 4}, norm), (Vec{0.5, 0.5, 0.0}));
  EXPECT_THROW(NormalizationOf({}), InvalidArgument);
  EXPECT_THROW(NormalizationOf({{}}), InvalidArgument);
  EXPECT_THROW(NormalizationOf({{1, 2}, {1}}), InvalidArgument);
}

// ---------------------------------------------------------------------------------------------
// Simplex-lattice weights

long Binomial(int n, int k) {
  long r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

TEST(ParetoWeightsTest, CountsSumsDistinctAndOrder) {
  const std::vector<std::pair<int, int>> cases = {{2, 4}, {3, 3}, {4, 2}, {1, 5}, {3, 12},
                                                  {5, 4}};
  for (const auto& c : cases) {
    const int m = c.first, h = c.second;
    const Points w = SimplexLatticeWeights(m, h);
    EXPECT_EQ(static_cast<long>(w.size()), Binomial(h + m - 1, m - 1)) << m << "," << h;
    std::set<Vec> distinct(w.begin(), w.end());
    EXPECT_EQ(distinct.size(), w.size());
    for (const Vec& v : w) {
      ASSERT_EQ(static_cast<int>(v.size()), m);
      double s = 0.0;
      for (double x : v) {
        s += x;
        EXPECT_GE(x, 0.0);
        const double k = x * h;
        EXPECT_NEAR(k, std::round(k), 1e-12);  // on the lattice
      }
      EXPECT_NEAR(s, 1.0, 1e-12);
    }
    // Deterministic documented order: lexicographically decreasing, (1,0..0) first.
    EXPECT_TRUE(std::is_sorted(w.rbegin(), w.rend()));
    EXPECT_EQ(w.front()[0], 1.0);
    EXPECT_EQ(w.back()[static_cast<std::size_t>(m - 1)], 1.0);
  }
  EXPECT_EQ(SimplexLatticeWeights(2, 4).size(), 5u);
  EXPECT_EQ(SimplexLatticeWeights(3, 3).size(), 10u);
  EXPECT_EQ(SimplexLatticeWeights(4, 2).size(), 10u);
  EXPECT_EQ(SimplexLatticeWeights(2, 4),
            (Points{{1, 0}, {0.75, 0.25}, {0.5, 0.5}, {0.25, 0.75}, {0, 1}}));
  EXPECT_THROW(SimplexLatticeWeights(0, 3), InvalidArgument);
  EXPECT_THROW(SimplexLatticeWeights(3, 0), InvalidArgument);
  EXPECT_THROW(SimplexLatticeWeights(30, 100), InvalidArgument);  // far too many
}

// ---------------------------------------------------------------------------------------------
// Augmented Chebyshev

TEST(ParetoChebyshevTest, Formula) {
  // max(0.5*0.2, 0.5*0.6) + 0.1 * (0.1 + 0.3) = 0.3 + 0.04.
  EXPECT_NEAR(AugmentedChebyshev({0.2, 0.6}, {0.5, 0.5}, 0.1), 0.34, 1e-15);
  EXPECT_DOUBLE_EQ(AugmentedChebyshev({1.0, 2.0, 3.0}, {0.2, 0.3, 0.5}, 0.0), 1.5);
  EXPECT_DOUBLE_EQ(AugmentedChebyshev({1.0, 2.0, 3.0}, {0.2, 0.3, 0.5}, 1e-3),
                   1.5 + 1e-3 * (0.2 + 0.6 + 1.5));
  EXPECT_DOUBLE_EQ(AugmentedChebyshev({-1.0, -2.0}, {0.5, 0.5}, 0.0), -0.5);
  EXPECT_TRUE(std::isnan(AugmentedChebyshev({kNaN, 0.0}, {0.5, 0.5}, 0.0)));
  EXPECT_THROW(AugmentedChebyshev({1.0}, {0.5, 0.5}, 0.0), InvalidArgument);
  EXPECT_THROW(AugmentedChebyshev({}, {}, 0.0), InvalidArgument);
}

TEST(ParetoChebyshevTest, ReachesNonConvexZdt2Front) {
  // ZDT2's front f2 = 1 - f1^2 is non-convex; ideal (0,0) and nadir (1,1), so it is already
  // normalised. Sample it densely and minimise each scalarisation over the sample.
  const int n = 20000;
  Points front;
  for (int i = 0; i <= n; ++i) {
    const double f1 = static_cast<double>(i) / n;
    front.push_back({f1, 1.0 - f1 * f1});
  }
  const Normalization norm = NormalizationOf(front);
  const Points weights = SimplexLatticeWeights(2, 10);
  std::set<int> chebyshev_hits, weighted_sum_hits;
  for (const Vec& w : weights) {
    int best = -1, best_ws = -1;
    double best_s = kInfD, best_ws_s = kInfD;
    for (int i = 0; i <= n; ++i) {
      const Vec f = Normalize(front[i], norm);
      const double s = AugmentedChebyshev(f, w, 1e-3);
      if (s < best_s) {
        best_s = s;
        best = i;
      }
      const double ws = w[0] * f[0] + w[1] * f[1];
      if (ws < best_ws_s) {
        best_ws_s = ws;
        best_ws = i;
      }
    }
    chebyshev_hits.insert(best);
    weighted_sum_hits.insert(best_ws);
    const double f1 = front[best][0], f2 = front[best][1];
    if (w[0] > 0.0 && w[1] > 0.0) {
      // The minimiser sits where the weighted objectives balance, w1 f1 = w2 f2, i.e. at
      // f1 = (-w1 + sqrt(w1^2 + 4 w2^2)) / (2 w2).
      EXPECT_NEAR(w[0] * f1, w[1] * f2, 1e-3) << "w=(" << w[0] << "," << w[1] << ")";
      const double analytic =
          (-w[0] + std::sqrt(w[0] * w[0] + 4.0 * w[1] * w[1])) / (2.0 * w[1]);
      EXPECT_NEAR(f1, analytic, 1e-3);
      EXPECT_GT(f1, 0.01);  // an interior, non-convex-part point
      EXPECT_LT(f1, 0.99);
    } else if (w[0] == 0.0) {
      EXPECT_EQ(best, n);  // minimises f2 only (rho breaks the tie): (1, 0)
    } else {
      EXPECT_EQ(best, 0);  // minimises f1 only: (0, 1)
    }
  }
  EXPECT_EQ(chebyshev_hits.size(), weights.size());  // every weight a distinct front point
  // A weighted sum only ever finds the two extremes of a concave front.
  EXPECT_EQ(weighted_sum_hits, (std::set<int>{0, n}));
}

// ---------------------------------------------------------------------------------------------
// Knee

TEST(ParetoKneeTest, HandMadeFront) {
  // Distances^2 to the origin: 1.0, 0.5, 0.25+0.36=0.61, 1.0.
  const Points front = {{0.0, 1.0}, {0.5, 0.5}, {0.5, 0.6}, {1.0, 0.0}};
  EXPECT_EQ(KneeIndex(front), 1);
  EXPECT_EQ(KneeIndex({{0.9, 0.1}, {0.2, 0.3}, {0.1, 0.8}, {0.3, 0.2}}), 1);  // tie: lowest
  EXPECT_EQ(KneeIndex({{0.3, 0.2}, {0.2, 0.3}}), 0);
  EXPECT_EQ(KneeIndex({{1.0, 0.0, 0.0}, {0.4, 0.4, 0.4}, {0.0, 0.0, 1.0}}), 1);
  EXPECT_EQ(KneeIndex({}), -1);
  EXPECT_EQ(KneeIndex({{kNaN, 0.0}, {0.9, 0.9}}), 1);  // NaN skipped
  EXPECT_EQ(KneeIndex({{kNaN, 0.0}}), -1);
  EXPECT_EQ(KneeIndex({{kInfD, 0.0}, {5.0, 5.0}}), 1);
  EXPECT_THROW(KneeIndex({{0.0, 1.0}, {0.5}}), InvalidArgument);
}

TEST(ParetoKneeTest, KneeOfNormalisedArchive) {
  ParetoArchive archive;
  archive.Insert(Feasible({10.0, 200.0}, 0));
  archive.Insert(Feasible({12.0, 120.0}, 1));
  archive.Insert(Feasible({20.0, 100.0}, 2));
  archive.Insert(Feasible({11.0, 190.0}, 3));
  const Points f = archive.Objectives();
  const Normalization norm = NormalizationOf(f);
  Points normalized;
  for (const Vec& v : f) normalized.push_back(Normalize(v, norm));
  // Normalised: id0 (0,1), id3 (0.1,0.9), id1 (0.2,0.2), id2 (1,0): the knee is id 1.
  const int knee = KneeIndex(normalized);
  ASSERT_GE(knee, 0);
  EXPECT_EQ(archive.entries()[static_cast<std::size_t>(knee)].id, 1);
}

}  // namespace
}  // namespace ringtune

TEST(KneeCandidates, TheFeasibleThatSettleTheMostAndOfThoseTheOnesThatDominateIfAnyDo) {
  //                          0      1     2     3      4     5
  const std::vector<bool> feasible = {true, true, false, true, true, true};
  const std::vector<long> settled = {5, 6, 7, 6, 6, 4};  // 2 settles 7 but is infeasible
  std::vector<bool> dominates = {true, false, true, true, false, true};
  auto of = [&] {
    return ringtune::KneeCandidatesOf(
        feasible.size(), [&](size_t i) { return feasible[i]; }, [&](size_t i) { return settled[i]; },
        [&](size_t i) { return dominates[i]; });
  };
  ringtune::KneeCandidates c = of();
  EXPECT_EQ(c.feasible, 5u);
  EXPECT_EQ(c.most_settled, 6);
  EXPECT_EQ(c.settle_most, 3u);  // 1, 3 and 4
  EXPECT_TRUE(c.any_dominates);
  EXPECT_EQ(c.index, (std::vector<size_t>{3}));
  dominates[3] = false;  // none of 1, 3, 4 dominates: all three stay
  c = of();
  EXPECT_FALSE(c.any_dominates);
  EXPECT_EQ(c.index, (std::vector<size_t>{1, 3, 4}));
  const ringtune::KneeCandidates none = ringtune::KneeCandidatesOf(
      3, [](size_t) { return false; }, [](size_t) { return 1L; }, [](size_t) { return true; });
  EXPECT_EQ(none.feasible, 0u);
  EXPECT_EQ(none.most_settled, -1);
  EXPECT_TRUE(none.index.empty());
}
