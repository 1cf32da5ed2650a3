// The refinement's cache of exclusive hypervolume contributions: bit for bit
// ExclusiveContributions() of the current points, however they changed since the last call.
#include "tuner/tune/contribution_cache.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "ringtune/config/errors.h"
#include "ringtune/tune/pareto.h"

namespace ringtune {
namespace {

using Vec = std::vector<double>;
using Points = std::vector<Vec>;

bool SameBits(const Vec& a, const Vec& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

/// A point on the sphere sum(f^2) = 1 (such points do not dominate each other) or, with
/// probability `wild`, one anywhere in [0, 1.2]^d (dominated, dominating or outside the
/// reference box).
Vec Draw(std::mt19937& rng, int d, double wild) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Vec p(static_cast<size_t>(d));
  if (u(rng) < wild) {
    for (double& v : p) v = 1.2 * u(rng);
    return p;
  }
  double s = 0.0;
  for (double& v : p) {
    v = 0.05 + u(rng);
    s += v * v;
  }
  for (double& v : p) v /= std::sqrt(s);
  return p;
}

/// Many calls on a set that loses and gains a few points each time: every call equals the
/// direct computation's bits and, on a front of mutually non-dominated points (wild = 0), most
/// values are reused (a third at least: the cache does its work).
void CheckEvolvingSet(int d, unsigned seed, double wild) {
  std::mt19937 rng(seed);
  const Vec ref(static_cast<size_t>(d), 1.1);
  std::vector<long> keys;
  Points points;
  long next_key = 0;
  for (int i = 0; i < 40; ++i) {
    keys.push_back(next_key++);
    points.push_back(Draw(rng, d, wild));
  }
  ContributionCache cache;
  size_t reused = 0, total = 0;
  for (int call = 0; call < 60; ++call) {
    const Vec got = cache.Contributions(keys, points, ref);
    const Vec want = ExclusiveContributions(points, ref);
    ASSERT_TRUE(SameBits(got, want)) << "d " << d << " seed " << seed << " call " << call;
    if (call > 0) {
      reused += cache.reused();
      total += points.size();
    }
    // Lose up to 2 points, gain up to 3, move one (same key, new point); shuffle the order.
    std::uniform_int_distribution<int> few(0, 2);
    for (int r = few(rng); r > 0 && points.size() > 3; --r) {
      const size_t at = std::uniform_int_distribution<size_t>(0, points.size() - 1)(rng);
      points.erase(points.begin() + static_cast<long>(at));
      keys.erase(keys.begin() + static_cast<long>(at));
    }
    for (int a = few(rng) + 1; a > 0; --a) {
      keys.push_back(next_key++);
      points.push_back(Draw(rng, d, wild));
    }
    if (call % 7 == 3) points[points.size() / 2] = Draw(rng, d, wild);
    if (call % 5 == 1) points.push_back(points.front()), keys.push_back(next_key++);  // a twin
    std::vector<size_t> order(points.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<long> k2;
    Points p2;
    for (size_t i : order) {
      k2.push_back(keys[i]);
      p2.push_back(points[i]);
    }
    keys = std::move(k2);
    points = std::move(p2);
  }
  if (wild == 0.0) {
    EXPECT_GT(reused, total / 3) << "d " << d << ": the cache recomputed nearly everything";
  }
}

TEST(ContributionCache, EqualsTheDirectContributionsAsTheSetChanges2D) {
  for (unsigned s = 1; s <= 3; ++s) {
    CheckEvolvingSet(2, s, 0.0);
    CheckEvolvingSet(2, s, 0.125);
  }
}

TEST(ContributionCache, EqualsTheDirectContributionsAsTheSetChanges3D) {
  for (unsigned s = 1; s <= 3; ++s) {
    CheckEvolvingSet(3, s, 0.0);
    CheckEvolvingSet(3, s, 0.125);
  }
}

TEST(ContributionCache, EqualsTheDirectContributionsAsTheSetChanges4D) {
  for (unsigned s = 1; s <= 3; ++s) {
    CheckEvolvingSet(4, s, 0.0);
    CheckEvolvingSet(4, s, 0.125);
  }
}

TEST(ContributionCache, APointGoneGivesItsNeighboursItsVolume) {
  // Three points on a 2D staircase: removing the middle one raises both others' contributions;
  // a cache that kept their values would return the old ones.
  const Vec ref = {1.0, 1.0};
  ContributionCache cache;
  const Vec before = cache.Contributions({1, 2, 3}, {{0.2, 0.6}, {0.4, 0.4}, {0.6, 0.2}}, ref);
  EXPECT_TRUE(SameBits(before, ExclusiveContributions({{0.2, 0.6}, {0.4, 0.4}, {0.6, 0.2}}, ref)));
  const Vec after = cache.Contributions({1, 3}, {{0.2, 0.6}, {0.6, 0.2}}, ref);
  EXPECT_TRUE(SameBits(after, ExclusiveContributions({{0.2, 0.6}, {0.6, 0.2}}, ref)));
  EXPECT_GT(after[0], before[0]);
  EXPECT_GT(after[1], before[2]);
}

TEST(ContributionCache, APointNewTakesFromItsNeighboursOnly) {
  // A new point between the first two lowers those two; the far one keeps its cached value.
  const Vec ref = {1.0, 1.0};
  ContributionCache cache;
  cache.Contributions({1, 2, 3}, {{0.1, 0.7}, {0.4, 0.4}, {0.7, 0.1}}, ref);
  const Points now = {{0.1, 0.7}, {0.4, 0.4}, {0.7, 0.1}, {0.3, 0.5}};
  const Vec got = cache.Contributions({1, 2, 3, 4}, now, ref);
  EXPECT_TRUE(SameBits(got, ExclusiveContributions(now, ref)));
  EXPECT_EQ(cache.reused(), 1u);
}

TEST(ContributionCache, AMovedPointIsRecomputedAndSoAreThoseItTouches) {
  const Vec ref = {1.0, 1.0, 1.0};
  ContributionCache cache;
  cache.Contributions({5, 6}, {{0.2, 0.5, 0.5}, {0.5, 0.2, 0.5}}, ref);
  const Points now = {{0.2, 0.5, 0.5}, {0.5, 0.3, 0.4}};
  EXPECT_TRUE(SameBits(cache.Contributions({5, 6}, now, ref), ExclusiveContributions(now, ref)));
  EXPECT_EQ(cache.reused(), 0u);
}

TEST(ContributionCache, ANewReferencePointStartsAfresh) {
  ContributionCache cache;
  const Points pts = {{0.2, 0.6}, {0.6, 0.2}};
  cache.Contributions({1, 2}, pts, {1.0, 1.0});
  EXPECT_TRUE(SameBits(cache.Contributions({1, 2}, pts, {2.0, 2.0}),
                       ExclusiveContributions(pts, {2.0, 2.0})));
  EXPECT_EQ(cache.reused(), 0u);
}

TEST(ContributionCache, RefusesMismatchedKeysAndSizes) {
  ContributionCache cache;
  EXPECT_THROW(cache.Contributions({1}, {{0.2, 0.6}, {0.6, 0.2}}, {1.0, 1.0}), InvalidArgument);
  EXPECT_THROW(cache.Contributions({1, 1}, {{0.2, 0.6}, {0.6, 0.2}}, {1.0, 1.0}),
               InvalidArgument);
  EXPECT_THROW(cache.Contributions({1, 2}, {{0.2, 0.6}, {0.6}}, {1.0, 1.0}), InvalidArgument);
}

}  // namespace
}  // namespace ringtune
