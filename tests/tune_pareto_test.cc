// Tests of tuner/pareto.h: dominance, the archive, exact hypervolume, normalisation,
// simplex-lattice weights, augmented Chebyshev scalarisation and the knee rule.
#include "ringtune/config/errors.h"
#include "ringtune/tune/pareto.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ringtune {
namespace {

using Vec = std::vector<double>;
using Points = std::vector<Vec>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfD = std::numeric_limits<double>::infinity();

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

// Expected archive content: maxima of ConstrainedDominates, f-duplicates collapsed to the
// lowest id, sorted by (f, id).
std::vector<std::pair<Vec, long>> BruteForceArchive(const std::vector<ArchiveEntry>& all) {
  std::vector<std::pair<Vec, long>> out;
  for (const ArchiveEntry& e : all) {
    bool keep = true;
    for (const ArchiveEntry& g : all) {
      if (ConstrainedDominates(g, e)) keep = false;
      if (&g != &e && g.f == e.f && !ConstrainedDominates(e, g) && g.id < e.id) keep = false;
    }
    if (keep) out.emplace_back(e.f, e.id);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::pair<Vec, long>> Content(const ParetoArchive& archive) {
  std::vector<std::pair<Vec, long>> out;
  for (const ArchiveEntry& e : archive.entries()) out.emplace_back(e.f, e.id);
  return out;
}

ArchiveEntry Feasible(Vec f, long id) {
  ArchiveEntry e;
  e.x = {static_cast<double>(id)};
  e.f = std::move(f);
  e.id = id;
  return e;
}

ArchiveEntry Infeasible(Vec f, long id, double violation) {
  ArchiveEntry e = Feasible(std::move(f), id);
  e.feasible = false;
  e.violation = violation;
  return e;
}

// Random entries on a coarse grid near the plane sum(f) = const, so that many are mutually
// non-dominated while ties, dominated points and equal objective vectors stay frequent.
std::vector<ArchiveEntry> RandomEntries(std::mt19937& rng, int n, int m, int levels,
                                        double feasible_fraction) {
  std::uniform_int_distribution<int> level(0, levels - 1);
  std::uniform_int_distribution<int> offset(0, 2);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> violation(1, 3);
  std::vector<ArchiveEntry> out;
  for (int i = 0; i < n; ++i) {
    Vec f(static_cast<std::size_t>(m));
    int sum = 0;
    for (int j = 0; j + 1 < m; ++j) {
      const int l = level(rng);
      sum += l;
      f[static_cast<std::size_t>(j)] = static_cast<double>(l);
    }
    f.back() = static_cast<double>((m - 1) * (levels - 1) - sum + offset(rng));
    if (unit(rng) < feasible_fraction) {
      out.push_back(Feasible(f, i));
    } else {
      out.push_back(Infeasible(f, i, static_cast<double>(violation(rng))));
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Dominance

TEST(ParetoDominatesTest, TruthTable) {
  EXPECT_TRUE(Dominates({1, 2}, {2, 3}));
  EXPECT_FALSE(Dominates({2, 3}, {1, 2}));
  EXPECT_TRUE(Dominates({1, 2}, {1, 3}));   // equal in one, better in the other
  EXPECT_FALSE(Dominates({1, 3}, {1, 2}));
  EXPECT_FALSE(Dominates({1, 2}, {1, 2}));  // equal vectors: neither dominates
  EXPECT_FALSE(Dominates({1, 3}, {2, 2}));  // incomparable
  EXPECT_FALSE(Dominates({2, 2}, {1, 3}));
  EXPECT_TRUE(Dominates({0}, {1}));
  EXPECT_FALSE(Dominates({1}, {1}));
  EXPECT_TRUE(Dominates({-1, -kInfD, 0}, {-1, 0, 0}));
  EXPECT_FALSE(Dominates({kNaN, 0}, {1, 1}));
  EXPECT_FALSE(Dominates({1, 1}, {kNaN, 2}));
  EXPECT_FALSE(Dominates({}, {}));
  EXPECT_THROW(Dominates({1, 2}, {1, 2, 3}), InvalidArgument);
}

TEST(ParetoDominatesTest, ConstrainedDominanceRules) {
  const ArchiveEntry fa = Feasible({1, 1}, 0);
  const ArchiveEntry fb = Feasible({2, 2}, 1);
  const ArchiveEntry fc = Feasible({0, 3}, 2);
  EXPECT_TRUE(ConstrainedDominates(fa, fb));
  EXPECT_FALSE(ConstrainedDominates(fb, fa));
  EXPECT_FALSE(ConstrainedDominates(fa, fc));
  EXPECT_FALSE(ConstrainedDominates(fc, fa));

  const ArchiveEntry great_but_infeasible = Infeasible({-10, -10}, 3, 0.1);
  EXPECT_TRUE(ConstrainedDominates(fb, great_but_infeasible));
  EXPECT_FALSE(ConstrainedDominates(great_but_infeasible, fb));

  const ArchiveEntry i_low = Infeasible({5, 5}, 4, 1.0);
  const ArchiveEntry i_high = Infeasible({0, 0}, 5, 2.0);
  const ArchiveEntry i_low_worse = Infeasible({6, 5}, 6, 1.0);
  const ArchiveEntry i_low_other = Infeasible({4, 7}, 7, 1.0);
  EXPECT_TRUE(ConstrainedDominates(i_low, i_high));  // less violation wins outright
  EXPECT_FALSE(ConstrainedDominates(i_high, i_low));
  EXPECT_TRUE(ConstrainedDominates(i_low, i_low_worse));  // equal violation: Pareto
  EXPECT_FALSE(ConstrainedDominates(i_low, i_low_other));
  EXPECT_FALSE(ConstrainedDominates(i_low_other, i_low));
  EXPECT_FALSE(ConstrainedDominates(i_low, i_low));
}

// ---------------------------------------------------------------------------------------------
// Archive

TEST(ParetoArchiveTest, DominatedInsertionRejected) {
  ParetoArchive archive;
  EXPECT_TRUE(archive.Insert(Feasible({1, 1}, 0)));
  EXPECT_FALSE(archive.Insert(Feasible({2, 2}, 1)));
  EXPECT_FALSE(archive.Insert(Feasible({1, 2}, 2)));  // weakly worse
  ASSERT_EQ(archive.size(), 1u);
  EXPECT_EQ(archive.entries()[0].id, 0);
}

TEST(ParetoArchiveTest, InsertionDominatingSeveralRemovesThem) {
  ParetoArchive archive;
  EXPECT_TRUE(archive.Insert(Feasible({1, 5}, 0)));
  EXPECT_TRUE(archive.Insert(Feasible({2, 4}, 1)));
  EXPECT_TRUE(archive.Insert(Feasible({3, 3}, 2)));
  EXPECT_TRUE(archive.Insert(Feasible({5, 1}, 3)));
  ASSERT_EQ(archive.size(), 4u);
  EXPECT_TRUE(archive.Insert(Feasible({2, 3}, 4)));  // dominates (2,4) and (3,3)
  const std::vector<std::pair<Vec, long>> expected = {
      {{1, 5}, 0}, {{2, 3}, 4}, {{5, 1}, 3}};
  EXPECT_EQ(Content(archive), expected);
  EXPECT_TRUE(archive.Insert(Feasible({0, 0}, 5)));  // dominates everything
  ASSERT_EQ(archive.size(), 1u);
  EXPECT_EQ(archive.entries()[0].id, 5);
}

TEST(ParetoArchiveTest, DuplicateObjectivesKeepLowerId) {
  {
    ParetoArchive archive;
    EXPECT_TRUE(archive.Insert(Feasible({1, 2}, 3)));
    EXPECT_FALSE(archive.Insert(Feasible({1, 2}, 7)));  // same f, higher id
    ASSERT_EQ(archive.size(), 1u);
    EXPECT_EQ(archive.entries()[0].id, 3);
  }
  {
    ParetoArchive archive;  // the other order: the lower id replaces the stored one
    EXPECT_TRUE(archive.Insert(Feasible({1, 2}, 7)));
    EXPECT_TRUE(archive.Insert(Feasible({1, 2}, 3)));
    ASSERT_EQ(archive.size(), 1u);
    EXPECT_EQ(archive.entries()[0].id, 3);
  }
  {
    ParetoArchive archive;  // equal id: the stored one stays
    ArchiveEntry a = Feasible({1, 2}, 3);
    a.flags = {"first"};
    ArchiveEntry b = Feasible({1, 2}, 3);
    b.flags = {"second"};
    EXPECT_TRUE(archive.Insert(a));
    EXPECT_FALSE(archive.Insert(b));
    ASSERT_EQ(archive.size(), 1u);
    EXPECT_EQ(archive.entries()[0].flags, std::vector<std::string>{"first"});
  }
  {
    ParetoArchive archive;  // 0.0 and -0.0 compare equal
    EXPECT_TRUE(archive.Insert(Feasible({0.0, 1.0}, 1)));
    EXPECT_FALSE(archive.Insert(Feasible({-0.0, 1.0}, 2)));
    EXPECT_EQ(archive.size(), 1u);
  }
}

TEST(ParetoArchiveTest, DuplicateDecisionVectorRejected) {
  ParetoArchive archive;
  ArchiveEntry a = Feasible({1, 3}, 0);
  a.x = {0.5, 0.25};
  ArchiveEntry b = Feasible({3, 1}, 1);  // non-dominated, but the same decision vector
  b.x = {0.5, 0.25};
  EXPECT_TRUE(archive.Insert(a));
  EXPECT_FALSE(archive.Insert(b));
  EXPECT_EQ(archive.size(), 1u);

  // Empty decision vectors are never duplicates of each other.
  ParetoArchive no_x;
  ArchiveEntry c = a, d = b;
  c.x.clear();
  d.x.clear();
  EXPECT_TRUE(no_x.Insert(c));
  EXPECT_TRUE(no_x.Insert(d));
  EXPECT_EQ(no_x.size(), 2u);

  // A dominating entry with the same decision vector replaces the stored one.
  ArchiveEntry better = Feasible({0, 0}, 5);
  better.x = {0.5, 0.25};
  EXPECT_TRUE(archive.Insert(better));
  ASSERT_EQ(archive.size(), 1u);
  EXPECT_EQ(archive.entries()[0].id, 5);
}

TEST(ParetoArchiveTest, EntriesSortedAndPayloadKept) {
  ParetoArchive archive;
  ArchiveEntry e = Feasible({3, 1}, 10);
  e.x = {1.0, 2.0, 3.0};
  e.flags = {"saturated", "slow"};
  archive.Insert(e);
  archive.Insert(Feasible({1, 3}, 11));
  archive.Insert(Feasible({2, 2}, 12));
  ASSERT_EQ(archive.size(), 3u);
  EXPECT_EQ(archive.entries()[0].f, (Vec{1, 3}));
  EXPECT_EQ(archive.entries()[1].f, (Vec{2, 2}));
  EXPECT_EQ(archive.entries()[2].f, (Vec{3, 1}));
  EXPECT_EQ(archive.entries()[2].x, (Vec{1.0, 2.0, 3.0}));
  EXPECT_EQ(archive.entries()[2].flags, (std::vector<std::string>{"saturated", "slow"}));
  EXPECT_EQ(archive.Objectives(), (Points{{1, 3}, {2, 2}, {3, 1}}));
  archive.Clear();
  EXPECT_TRUE(archive.empty());
  EXPECT_FALSE(archive.has_feasible());
}

TEST(ParetoArchiveTest, RandomInsertionsStayNonDominatedAndExact) {
  std::mt19937 rng(12345u);
  for (int m : {2, 3, 4}) {
    const std::vector<ArchiveEntry> all = RandomEntries(rng, 600, m, 12, 1.0);
    ParetoArchive archive;
    for (const ArchiveEntry& e : all) {
      archive.Insert(e);
      // The invariant holds after every insertion, checked over all pairs.
      const std::vector<ArchiveEntry>& s = archive.entries();
      for (std::size_t i = 0; i < s.size(); ++i) {
        for (std::size_t j = 0; j < s.size(); ++j) {
          if (i == j) continue;
          ASSERT_FALSE(Dominates(s[i].f, s[j].f)) << "m=" << m;
          ASSERT_NE(s[i].f, s[j].f) << "m=" << m;
        }
      }
    }
    EXPECT_GT(archive.size(), 2u);
    EXPECT_EQ(Content(archive), BruteForceArchive(all)) << "m=" << m;
  }
}

TEST(ParetoArchiveTest, PermutationInvariance) {
  std::mt19937 rng(2024u);
  for (double feasible_fraction : {1.0, 0.3, 0.0}) {
    std::vector<ArchiveEntry> all = RandomEntries(rng, 300, 3, 8, feasible_fraction);
    const std::vector<std::pair<Vec, long>> expected = BruteForceArchive(all);
    ASSERT_FALSE(expected.empty());
    for (int trial = 0; trial < 8; ++trial) {
      if (trial == 1) {
        std::reverse(all.begin(), all.end());
      } else if (trial > 1) {
        std::shuffle(all.begin(), all.end(), rng);
      }
      ParetoArchive archive;
      for (const ArchiveEntry& e : all) archive.Insert(e);
      EXPECT_EQ(Content(archive), expected)
          << "feasible fraction " << feasible_fraction << ", trial " << trial;
    }
  }
}

TEST(ParetoArchiveTest, FeasibleInfeasibleRule) {
  ParetoArchive archive;
  // Only infeasible points: the least-violation ones, Pareto-filtered by objectives.
  EXPECT_TRUE(archive.Insert(Infeasible({5, 5}, 0, 2.0)));
  EXPECT_FALSE(archive.has_feasible());
  EXPECT_TRUE(archive.Insert(Infeasible({9, 9}, 1, 1.0)));  // less violation: replaces id 0
  EXPECT_EQ(Content(archive), (std::vector<std::pair<Vec, long>>{{{9, 9}, 1}}));
  EXPECT_FALSE(archive.Insert(Infeasible({0, 0}, 2, 1.5)));  // better f, more violation
  EXPECT_TRUE(archive.Insert(Infeasible({6, 10}, 3, 1.0)));  // same violation, non-dominated
  EXPECT_TRUE(archive.Insert(Infeasible({7, 7}, 4, 1.0)));   // same violation, dominates id 1
  EXPECT_EQ(Content(archive),
            (std::vector<std::pair<Vec, long>>{{{6, 10}, 3}, {{7, 7}, 4}}));
  EXPECT_FALSE(archive.Insert(Infeasible({7, 7}, 5, 1.0)));  // duplicate

  // The first feasible point, however poor, removes every infeasible one.
  EXPECT_TRUE(archive.Insert(Feasible({100, 100}, 6)));
  EXPECT_TRUE(archive.has_feasible());
  EXPECT_EQ(Content(archive), (std::vector<std::pair<Vec, long>>{{{100, 100}, 6}}));
  // Infeasible points never enter afterwards, even with better objectives and zero violation.
  EXPECT_FALSE(archive.Insert(Infeasible({-1, -1}, 7, 0.0)));
  EXPECT_TRUE(archive.Insert(Feasible({50, 200}, 8)));
  EXPECT_EQ(archive.size(), 2u);
  for (const ArchiveEntry& e : archive.entries()) EXPECT_TRUE(e.feasible);

  // Equal objectives, different feasibility: the feasible one wins whatever the ids.
  ParetoArchive tie;
  EXPECT_TRUE(tie.Insert(Infeasible({1, 1}, 0, 0.5)));
  EXPECT_TRUE(tie.Insert(Feasible({1, 1}, 9)));
  ASSERT_EQ(tie.size(), 1u);
  EXPECT_EQ(tie.entries()[0].id, 9);
}

TEST(ParetoArchiveTest, InvalidEntriesThrow) {
  ParetoArchive archive;
  EXPECT_THROW(archive.Insert(Feasible({}, 0)), InvalidArgument);
  EXPECT_THROW(archive.Insert(Feasible({1, kNaN}, 0)), InvalidArgument);
  EXPECT_THROW(archive.Insert(Infeasible({1, 1}, 0, -1.0)), InvalidArgument);
  EXPECT_THROW(archive.Insert(Infeasible({1, 1}, 0, kNaN)), InvalidArgument);
  EXPECT_TRUE(archive.empty());
  EXPECT_TRUE(archive.Insert(Feasible({1, 1}, 0)));
  EXPECT_THROW(archive.Insert(Feasible({0, 0, 0}, 1)), InvalidArgument);
  EXPECT_EQ(archive.size(), 1u);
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

// ---------------------------------------------------------------------------------------------
// Hypervolume improvement and exclusive contributions

namespace ringtune {
namespace {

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

}  // namespace
}  // namespace ringtune
