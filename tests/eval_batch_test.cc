// Batch evaluation: bit-identical at every thread count and SIMD width the CPU has (the others
// are skipped with a message), aggregates equal to a hand reduction, per-scenario metrics equal
// to a plain single-scenario simulation, divergence penalties.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "metrics_bits.h"
#include "ringtune/eval/batch.h"
#include "ringtune/config/config.h"
#include "ringtune/eval/scenarios.h"

namespace ringtune {
namespace {

// 20 scenarios: base, sturn, turn, windy, and 16 generated ones with mixed leaders, wind and
// gusts; non-default gains; aggregations mean / max / cvar:0.25 / cvar:0.33 / cvar:1.
const std::string kBatchConfig = std::string(RINGTUNE_TEST_DATA) + "/evaluate_batch.json";

using ringtune_test::Fields;
using ringtune_test::SameBits;

void ExpectSameEvaluation(const Evaluation& a, const Evaluation& b) {
  ASSERT_EQ(a.per_scenario.size(), b.per_scenario.size());
  for (size_t i = 0; i < a.per_scenario.size(); ++i) {
    EXPECT_TRUE(SameBits(Fields(a.per_scenario[i]), Fields(b.per_scenario[i]))) << "scenario " << i;
  }
  EXPECT_TRUE(SameBits(a.aggregate, b.aggregate));
  EXPECT_EQ(a.settled, b.settled);
  EXPECT_EQ(a.diverged, b.diverged);
}

/// The SIMD widths this CPU has (the others are skipped with a message): the determinism tests
/// below run at each.
std::vector<SimdWidth> Widths() {
  std::vector<SimdWidth> out;
  for (SimdWidth w : {SimdWidth::kScalar, SimdWidth::kAvx2, SimdWidth::kAvx512}) {
    if (SimdWidthSupported(w)) {
      out.push_back(w);
    } else {
      std::printf("  skipping width %s: this CPU has %s\n", SimdWidthName(w),
                  SupportedSimdWidths().c_str());
    }
  }
  return out;
}

TEST(Batch, TheTestBatchIsMixed) {
  const Config c = LoadConfig(kBatchConfig);
  const Batch batch(c);
  ASSERT_GE(batch.size(), 16u);
  bool kinds[3] = {}, wind = false, gust = false, radius = false, ubar = false;
  for (const ScenarioSpec& s : batch.scenarios()) {
    kinds[static_cast<int>(s.leader.kind)] = true;
    radius |= s.ring_radius != c.ring.radius;  // a scenario-specific tolerance 0.05*Rr
    ubar |= s.ubar != c.controller.ubar;
    wind |= s.disturbance.constant.norm() > 0;
    gust |= s.disturbance.HasGust();
  }
  EXPECT_TRUE(kinds[0] && kinds[1] && kinds[2]);
  EXPECT_TRUE(wind);
  EXPECT_TRUE(gust);
  EXPECT_TRUE(radius);
  EXPECT_TRUE(ubar);
  const Evaluation e = Evaluate(batch, c.aggregation, c.gains, 1);
  EXPECT_GT(e.settled, 0);  // both settled and unsettled scenarios, so both branches count
  EXPECT_LT(e.settled, static_cast<long>(batch.size()));
  EXPECT_EQ(e.diverged, 0);
}

TEST(Batch, BitIdenticalAtOneTwoAndThreeThreads) {
  const Config c = LoadConfig(kBatchConfig);
  for (SimdWidth w : Widths()) {
    SCOPED_TRACE(SimdWidthName(w));
    Batch batch(c);
    batch.set_simd(w);
    for (const Gains& g : {c.gains, Gains{}, Gains{4.0, 0.5, 1.2, 1.0, 2.0, 15.0}}) {
      const Evaluation one = Evaluate(batch, c.aggregation, g, 1);
      const Evaluation two = Evaluate(batch, c.aggregation, g, 2);
      const Evaluation three = Evaluate(batch, c.aggregation, g, 3);
      const Evaluation again = Evaluate(batch, c.aggregation, g, 2);
      ExpectSameEvaluation(one, two);
      ExpectSameEvaluation(one, three);
      ExpectSameEvaluation(one, again);
    }
    // A batch built again from the same config gives the same bits (at the default width).
    const Batch other(LoadConfig(kBatchConfig));
    ExpectSameEvaluation(Evaluate(batch, c.aggregation, c.gains, 2),
                         Evaluate(other, c.aggregation, c.gains, 1));
  }
}

TEST(Batch, EvaluateEachEqualsEvaluateAtEveryThreadCount) {
  const Config c = LoadConfig(kBatchConfig);
  for (SimdWidth w : Widths()) {
    SCOPED_TRACE(SimdWidthName(w));
    Batch batch(c);
    batch.set_simd(w);
    const std::vector<Gains> list = {c.gains, Gains{}, Gains{4.0, 0.5, 1.2, 1.0, 2.0, 15.0},
                                     Gains{0.7, 7.5, 0.09, 0.3, 2.5, kInf},
                                     Gains{1e-9, 1e-9, 1.0, 1e4, 0.0, kInf}};  // diverges
    std::vector<Evaluation> one_by_one;
    for (const Gains& g : list) one_by_one.push_back(Evaluate(batch, c.aggregation, g, 1));
    EXPECT_GT(one_by_one.back().diverged, 0);
    for (int threads : {1, 2, 3, 8}) {
      const std::vector<Evaluation> each = EvaluateEach(batch, c.aggregation, list, threads);
      ASSERT_EQ(each.size(), list.size());
      for (size_t i = 0; i < list.size(); ++i) {
        SCOPED_TRACE("threads " + std::to_string(threads) + ", gains " + std::to_string(i));
        ExpectSameEvaluation(each[i], one_by_one[i]);
        EXPECT_EQ(std::memcmp(&each[i].gains, &list[i], sizeof(Gains)), 0);
        EXPECT_EQ(each[i].scenarios, static_cast<long>(batch.size()));
      }
    }
    // One vector runs its scenarios on the threads, with the same bits.
    const std::vector<Evaluation> single = EvaluateEach(batch, c.aggregation, {list[2]}, 3);
    ASSERT_EQ(single.size(), 1u);
    ExpectSameEvaluation(single[0], one_by_one[2]);
    EXPECT_TRUE(EvaluateEach(batch, c.aggregation, {}, 2).empty());
  }
}

// The documented reductions, written out: index-order mean, max, and the mean of the worst
// ceil(alpha*n) values summed in descending order.
double HandMean(const std::vector<double>& v) {
  double sum = 0.0;
  for (size_t i = 0; i < v.size(); ++i) sum += v[i];
  return sum / static_cast<double>(v.size());
}
double HandMax(const std::vector<double>& v) {
  double m = v[0];
  for (size_t i = 1; i < v.size(); ++i) m = v[i] > m ? v[i] : m;
  return m;
}
double HandCvar(std::vector<double> v, double alpha) {
  const size_t m = static_cast<size_t>(std::ceil(alpha * static_cast<double>(v.size())));
  if (m == v.size()) return HandMean(v);
  std::sort(v.begin(), v.end(), std::greater<double>());
  double sum = 0.0;
  for (size_t i = 0; i < m; ++i) sum += v[i];
  return sum / static_cast<double>(m);
}

TEST(Batch, AggregatesEqualAHandReduction) {
  const Config c = LoadConfig(kBatchConfig);
  const Batch batch(c);
  const Evaluation e = Evaluate(batch, c.aggregation, c.gains, 2);
  const size_t n = batch.size();
  ASSERT_EQ(n, 20u);
  ASSERT_EQ(e.aggregate.size(), static_cast<size_t>(kNumMetrics));
  auto column = [&](const std::string& name) {
    std::vector<double> v;
    for (const Metrics& m : e.per_scenario) {
      double x = 0;
      EXPECT_TRUE(MetricValue(m, name, &x));
      v.push_back(x);
    }
    return v;
  };
  auto agg = [&](const std::string& name) { return e.aggregate[MetricIndex(name)]; };
  // The config's aggregation section: default mean, settling_time max, overshoot cvar:0.25
  // (5 of 20), control_effort cvar:0.33 (ceil 6.6 = 7 of 20), peak_xi cvar:1 (the mean),
  // final_ring_error max.
  EXPECT_EQ(agg("settling_time"), HandMax(column("settling_time")));
  EXPECT_EQ(agg("final_ring_error"), HandMax(column("final_ring_error")));
  EXPECT_EQ(agg("overshoot"), HandCvar(column("overshoot"), 0.25));
  EXPECT_EQ(agg("control_effort"), HandCvar(column("control_effort"), 0.33));
  EXPECT_EQ(agg("peak_xi"), HandMean(column("peak_xi")));
  for (const char* name : {"overshoot_axial", "overshoot_radial", "saturation_duration",
                           "f2_oscillation_energy"}) {
    EXPECT_EQ(agg(name), HandMean(column(name))) << name;
  }
  // The cvar tails are real tails here (not degenerate): strictly between mean and max.
  const auto effort = column("control_effort");
  EXPECT_GT(agg("control_effort"), HandMean(effort));
  EXPECT_LT(agg("control_effort"), HandMax(effort));

  // The settled / diverged counts are the per-scenario flags counted.
  long settled = 0, diverged = 0;
  for (const Metrics& m : e.per_scenario) settled += m.settled, diverged += m.diverged;
  EXPECT_EQ(e.settled, settled);
  EXPECT_EQ(e.diverged, diverged);

  // AggregateMetrics on the same per-scenario metrics with another spec.
  AggregationSpec all_max;
  all_max.per_metric.assign(kNumMetrics, Aggregation{AggregationKind::kMax, 1.0});
  const std::vector<double> maxes = AggregateMetrics(e.per_scenario, all_max);
  for (int m = 0; m < kNumMetrics; ++m)
    EXPECT_EQ(maxes[m], HandMax(column(MetricNames()[m]))) << MetricNames()[m];
}

TEST(Batch, PerScenarioMetricsEqualASingleSimulation) {
  const Config c = LoadConfig(kBatchConfig);
  const Batch batch(c);
  const Gains g{6.0, 1.0, 0.4, 3.0, 0.5, 30.0};
  const Evaluation e = Evaluate(batch, c.aggregation, g, 2);
  const std::vector<ScenarioSpec> specs = ResolveScenarios(c);
  ASSERT_EQ(specs.size(), batch.size());
  for (size_t i = 0; i < batch.size(); ++i) {
    SCOPED_TRACE(specs[i].name);
    EXPECT_EQ(ScenarioJson(batch.scenarios()[i]), ScenarioJson(specs[i]));
    const double tol = SettleTolerance(c, specs[i].ring_radius);
    // On the batch's own Plant, and on a Plant made afresh from the spec.
    const Metrics direct = SimulateMetrics(batch.plant(i), g, tol);
    const Metrics fresh = SimulateMetrics(MakePlant(c, specs[i]), g, tol);
    EXPECT_TRUE(SameBits(Fields(e.per_scenario[i]), Fields(direct)));
    EXPECT_TRUE(SameBits(Fields(e.per_scenario[i]), Fields(fresh)));
    EXPECT_EQ(batch.metric_settings(i).tol, 0.05 * specs[i].ring_radius);
  }
}

TEST(Batch, AbsurdGainsDivergeWithFinitePenalties) {
  const Config c = LoadConfig(kBatchConfig);
  const Batch batch(c);
  Gains g = c.gains;
  g.k2 = 1e9;
  const Evaluation e = Evaluate(batch, c.aggregation, g, 2);
  long diverged = 0;
  for (size_t i = 0; i < e.per_scenario.size(); ++i) {
    SCOPED_TRACE(i);
    const Metrics& m = e.per_scenario[i];
    for (double x : Fields(m)) EXPECT_TRUE(std::isfinite(x));
    if (!m.diverged) continue;
    ++diverged;
    EXPECT_FALSE(m.settled);
    EXPECT_NE(m.termination, Termination::kCompleted);
    // The documented penalty table (objectives/metrics.h) for this batch's bounds.
    const MetricSettings& s = batch.metric_settings(i);
    EXPECT_EQ(m.overshoot, s.max_distance);
    EXPECT_EQ(m.final_ring_error, s.max_distance);
    EXPECT_EQ(m.saturation_duration, s.T);
    EXPECT_EQ(m.peak_xi, s.max_internal);
    EXPECT_EQ(m.settling_time, s.T + s.T * (s.max_distance - s.tol) / s.tol);
    EXPECT_EQ(m.control_effort, s.T * s.ubar.squaredNorm());
  }
  EXPECT_EQ(diverged, static_cast<long>(batch.size()));  // k2*dt = 1e7: RK4 blows up everywhere
  EXPECT_EQ(e.diverged, diverged);
  EXPECT_EQ(e.settled, 0);
  for (double a : e.aggregate) EXPECT_TRUE(std::isfinite(a));
  // Penalties are deterministic too.
  ExpectSameEvaluation(e, Evaluate(batch, c.aggregation, g, 1));
}

TEST(Batch, DefaultThreadsIsPositive) { EXPECT_GE(DefaultThreads(), 1); }

}  // namespace
}  // namespace ringtune
