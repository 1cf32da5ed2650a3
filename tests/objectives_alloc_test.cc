// MetricsAccumulator as Simulate()'s observer allocates nothing (objectives/metrics.h's contract:
// Add() is O(1) and allocation-free), checked by counting every call of the global operator new
// during Simulate() + Finish(), during SimulateMetrics(), and on the divergence-penalty path, for
// straight, sturn and turn leaders with disturbances on.
//
// The counting operators (tests/alloc_counter.h) are global for the whole ringtune_objectives_tests binary
// (the same as tests/core_alloc_test.cc's in the core binary). They only count (one relaxed
// atomic increment) and forward to malloc/free, so the other tests are unaffected.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "ringtune/core/model.h"
#include "ringtune/core/simulate.h"
#include "objectives/batch_metrics.h"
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

// The batched lane simulator at every width the CPU has: all six cases in one call (groups of
// 1, 4 or 8 lanes, mixed leaders, calm and windy, and a lane that diverges), no allocation, and
// each lane's Metrics equal to SimulateMetrics()'s.
TEST(ObjectivesAlloc, SimulateMetricsLanesAtEveryWidth) {
  std::vector<test::PaperCase> cases = Cases();
  cases.push_back(test::PaperCase2Damped());
  cases.back().plant.sim.max_distance = 55.0;  // diverges (see DivergedRunPenalty)
  for (test::PaperCase& c : cases) c.gains = cases[0].gains;  // one Gains per group
  std::vector<const Plant*> plants;
  std::vector<MetricSettings> settings;
  for (const test::PaperCase& c : cases) settings.push_back(MakeMetricSettings(c.plant, 0.0));
  std::vector<const MetricSettings*> sp;
  for (size_t i = 0; i < cases.size(); ++i) {
    plants.push_back(&cases[i].plant);
    sp.push_back(&settings[i]);
  }
  std::vector<Metrics> expected;
  for (const test::PaperCase& c : cases) expected.push_back(SimulateMetrics(c.plant, c.gains, 0.0));
  for (SimdWidth w : {SimdWidth::kScalar, SimdWidth::kAvx2, SimdWidth::kAvx512}) {
    if (!SimdWidthSupported(w)) {
      std::printf("  skipping %s: this CPU has %s\n", SimdWidthName(w), SupportedSimdWidths().c_str());
      continue;
    }
    SCOPED_TRACE(SimdWidthName(w));
    const int lanes = SimdLanes(w);
    std::vector<Metrics> out(cases.size());
    const long before = Allocations();
    for (size_t first = 0; first < cases.size(); first += static_cast<size_t>(lanes)) {
      const int count = static_cast<int>(std::min(cases.size() - first, static_cast<size_t>(lanes)));
      SimulateMetricsLanes(w, plants.data() + first, sp.data() + first, count, cases[0].gains,
                           out.data() + first);
    }
    long allocations = Allocations() - before;
    EXPECT_EQ(allocations, 0);
    // With the groups' forcing tables (built first, outside the count): still nothing.
    std::vector<std::vector<double>> tables;
    for (size_t first = 0; first < cases.size(); first += static_cast<size_t>(lanes)) {
      const int count = static_cast<int>(std::min(cases.size() - first, static_cast<size_t>(lanes)));
      tables.emplace_back(ForcingTableSize(w, plants.data() + first, count));
      BuildForcingTable(w, plants.data() + first, count, tables.back().data());
    }
    std::vector<Metrics> tabulated(cases.size());
    const long before_tables = Allocations();
    for (size_t first = 0, g = 0; first < cases.size(); first += static_cast<size_t>(lanes), ++g) {
      const int count = static_cast<int>(std::min(cases.size() - first, static_cast<size_t>(lanes)));
      SimulateMetricsLanes(w, plants.data() + first, sp.data() + first, count, cases[0].gains,
                           tabulated.data() + first, tables[g].empty() ? nullptr : tables[g].data());
    }
    allocations = Allocations() - before_tables;
    EXPECT_EQ(allocations, 0);
    for (size_t i = 0; i < cases.size(); ++i) {
      EXPECT_EQ(std::memcmp(&tabulated[i].settling_time, &out[i].settling_time, sizeof(double)), 0) << i;
      EXPECT_EQ(std::memcmp(&tabulated[i].control_effort, &out[i].control_effort, sizeof(double)), 0) << i;
    }
    for (size_t i = 0; i < cases.size(); ++i) {
      EXPECT_EQ(std::memcmp(&out[i].settling_time, &expected[i].settling_time, sizeof(double)), 0) << i;
      EXPECT_EQ(std::memcmp(&out[i].control_effort, &expected[i].control_effort, sizeof(double)), 0) << i;
      EXPECT_EQ(out[i].diverged, expected[i].diverged) << i;
    }
    EXPECT_TRUE(out.back().diverged);
  }
}

}  // namespace
}  // namespace ringtune
