// Tests of tune/pareto.h's dominance (Dominates, ConstrainedDominates) and of ParetoArchive,
// against a brute-force archive.
#include "ringtune/config/errors.h"
#include "ringtune/tune/pareto.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "tests/tune_pareto_points.h"

namespace ringtune {
namespace {

// ---------------------------------------------------------------------------------------------
// Reference implementations, deliberately naive.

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

}  // namespace
}  // namespace ringtune
