// MetricsAccumulator as Simulate()'s observer allocates nothing (objectives/metrics.h's contract:
// Add() is O(1) and allocation-free), checked by counting every call of the global operator new
// during Simulate() + Finish(), during SimulateMetrics(), and on the divergence-penalty path, for
// straight, sturn and turn leaders with disturbances on.
//
// The replacement operators below are global for the whole ringtune_objectives_tests binary
// (the same as tests/core_alloc_test.cc's in the core binary). They only count (one relaxed
// atomic increment) and forward to malloc/free, so the other tests are unaffected.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "core/model.h"
#include "core/simulate.h"
#include "objectives/metrics.h"
#include "tests/core_paper_cases.h"

namespace {

std::atomic<long> g_allocations{0};

void* CountedAlloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}

void* CountedAlignedAlloc(std::size_t n, std::align_val_t al) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(al);
  const std::size_t size = n == 0 ? a : (n + a - 1) / a * a;  // aligned_alloc: a multiple of a
  return std::aligned_alloc(a, size);
}

}  // namespace

void* operator new(std::size_t n) {
  if (void* p = CountedAlloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = CountedAlloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return CountedAlloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return CountedAlloc(n); }
void* operator new(std::size_t n, std::align_val_t al) {
  if (void* p = CountedAlignedAlloc(n, al)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t al) {
  if (void* p = CountedAlignedAlloc(n, al)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  return CountedAlignedAlloc(n, al);
}
void* operator new[](std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  return CountedAlignedAlloc(n, al);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}

namespace ringtune {
namespace {

long Allocations() { return g_allocations.load(std::memory_order_relaxed); }

std::vector<double>* volatile g_escape = nullptr;

Disturbance Windy() {
  Disturbance d;
  d.constant = Vec3(0.3, -0.2, 0.1);
  d.gust_amplitude = Vec3(0.5, 0.4, 0.2);
  d.gust_frequency = Vec3(0.1, 0.2, 0.05);
  d.gust_phase = Vec3(0.0, 1.0, 2.0);
  return d;
}

/// The scenarios: the paper's case 2 (straight), its s-turn, and a turn, each calm and windy.
std::vector<test::PaperCase> Cases() {
  std::vector<test::PaperCase> cases;
  cases.push_back(test::PaperCase2Damped());
  cases.push_back(test::PaperSturn());
  test::PaperCase turn = test::PaperCase2Damped();
  LeaderParams lp = turn.plant.leader.params();
  lp.kind = LeaderKind::kTurn;
  turn.plant.leader = LeaderModel(lp);
  cases.push_back(turn);
  for (size_t i = 0, n = cases.size(); i < n; ++i) {
    cases.push_back(cases[i]);
    cases.back().plant.disturbance = Windy();
  }
  return cases;
}

TEST(ObjectivesAlloc, CounterSeesOperatorNew) {
  const long before = Allocations();
  g_escape = new std::vector<double>(100, 1.0);
  const long after = Allocations();
  delete g_escape;
  g_escape = nullptr;
  EXPECT_GE(after - before, 2);
}

TEST(ObjectivesAlloc, SimulateWithMetricsAccumulator) {
  for (const test::PaperCase& c : Cases()) {
    SCOPED_TRACE(LeaderKindName(c.plant.leader.params().kind));
    const MetricSettings settings = MakeMetricSettings(c.plant, 0.0);
    MetricsAccumulator acc(settings, c.plant.ring);
    const long before = Allocations();
    const SimStatus status = Simulate(c.plant, c.gains, acc);
    const Metrics m = acc.Finish(status);
    const long allocations = Allocations() - before;
    EXPECT_EQ(allocations, 0);
    EXPECT_FALSE(m.diverged);
    EXPECT_EQ(acc.samples(), c.plant.sim.Steps() + 1);
  }
}

TEST(ObjectivesAlloc, SimulateMetrics) {
  for (const test::PaperCase& c : Cases()) {
    SCOPED_TRACE(LeaderKindName(c.plant.leader.params().kind));
    const long before = Allocations();
    const Metrics m = SimulateMetrics(c.plant, c.gains, 0.0);
    const long allocations = Allocations() - before;
    EXPECT_EQ(allocations, 0);
    EXPECT_TRUE(std::isfinite(m.settling_time));
  }
}

TEST(ObjectivesAlloc, DivergedRunPenalty) {
  test::PaperCase c = test::PaperCase2Damped();
  c.plant.sim.max_distance = 55.0;  // |p_f - p_l| starts at ~54.8 m and grows at first
  MetricsAccumulator acc(MakeMetricSettings(c.plant, 0.0), c.plant.ring);
  const long before = Allocations();
  const Metrics m = acc.Finish(Simulate(c.plant, c.gains, acc));
  const long allocations = Allocations() - before;
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(m.diverged);
}

}  // namespace
}  // namespace ringtune
