// MetricsAccumulator as Simulate()'s observer allocates nothing (objectives/metrics.h's contract:
// Add() is O(1) and allocation-free), checked by counting every call of the global operator new
// during Simulate() + Finish(), during SimulateMetrics(), and on the divergence-penalty path, for
// straight, sturn and turn leaders with disturbances on.
//
// The counting operators (tests/alloc_counter.h) are global for the whole ringtune_objectives_tests binary
// (the same as tests/core_alloc_test.cc's in the core binary). They only count (one relaxed
// atomic increment) and forward to malloc/free, so the other tests are unaffected.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "ringtune/core/model.h"
#include "ringtune/core/simulate.h"
#include "ringtune/objectives/metrics.h"
#include "tests/alloc_counter.h"
#include "tests/core_paper_cases.h"

namespace ringtune {
namespace {

long Allocations() { return AllocationCount(); }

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
