// Tests of objectives/metrics: hand-made signals with hand-computed answers, the divergence
// penalty, NaN handling, the registry, and one run of the paper's case 2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "ringtune/core/simulate.h"
#include "ringtune/objectives/metrics.h"
#include "tests/core_scalar.h"

namespace ringtune {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// dt = 0.5 and small integers keep every expected value exact in binary.
MetricSettings Settings(long steps) {
  MetricSettings s;
  s.dt = 0.5;
  s.steps = steps;
  s.T = 0.5 * static_cast<double>(steps);
  s.tol = 1.0;
  s.ubar = Vec3(1.0, 2.0, 2.0);
  s.max_distance = 100.0;
  s.max_internal = 1000.0;
  return s;
}

SimStatus Completed(const MetricSettings& s) {
  SimStatus st;
  st.termination = Termination::kCompleted;
  st.steps = s.steps;
  st.t_end = s.T;
  return st;
}

// A quiet sample: on the ring, nothing saturated, f2 > 0 so no oscillation is triggered.
MetricSample Quiet(long k) {
  MetricSample m;
  m.k = k;
  m.axial = 0.0;
  m.radial = 0.0;
  m.f2 = 1.0;
  m.ring_error = 0.0;
  return m;
}

// Feeds one sample per value, k = 0..values.size()-1, with `set` filling in the field.
template <class Set>
Metrics Feed(const MetricSettings& s, const std::vector<double>& values, Set set) {
  EXPECT_EQ(static_cast<long>(values.size()), s.steps + 1) << "test signal length";
  MetricsAccumulator acc(s);
  for (size_t k = 0; k < values.size(); ++k) {
    MetricSample m = Quiet(static_cast<long>(k));
    set(&m, values[k]);
    acc.Add(m);
  }
  return acc.Finish(Completed(s));
}

Metrics RunErrors(const MetricSettings& s, const std::vector<double>& e) {
  return Feed(s, e, [](MetricSample* m, double v) { m->ring_error = v; });
}

Metrics RunF2(const MetricSettings& s, const std::vector<double>& f2) {
  return Feed(s, f2, [](MetricSample* m, double v) { m->f2 = v; });
}

void ExpectAllFinite(const Metrics& m) {
  for (int i = 0; i < kNumMetrics; ++i) EXPECT_TRUE(std::isfinite(MetricAt(m, i))) << i;
  EXPECT_TRUE(std::isfinite(m.true_settling_time));
  EXPECT_TRUE(std::isfinite(m.t_end));
}

// ---- settling_time ------------------------------------------------------------------------

TEST(SettlingTime, NeverSettlesGivesObjectiveFormula) {
  const MetricSettings s = Settings(4);  // T = 2, tol = 1
  const Metrics m = RunErrors(s, {5.0, 5.0, 5.0, 5.0, 3.0});
  EXPECT_FALSE(m.settled);
  EXPECT_FALSE(m.diverged);
  // T + T*(e(T) - tol)/tol = 2 + 2*(3 - 1)/1 = 6.
  EXPECT_EQ(m.settling_time, 6.0);
  EXPECT_EQ(m.true_settling_time, 6.0);
  EXPECT_EQ(m.final_ring_error, 3.0);
}

TEST(SettlingTime, InsideEarlierButOutsideAtTheEndIsNotSettled) {
  const MetricSettings s = Settings(4);
  const Metrics m = RunErrors(s, {0.0, 0.0, 0.0, 0.0, 1.5});
  EXPECT_FALSE(m.settled);
  EXPECT_EQ(m.settling_time, 2.0 + 2.0 * 0.5);  // 3
}

TEST(SettlingTime, SettledFromTheStartIsZero) {
  const MetricSettings s = Settings(4);
  const Metrics m = RunErrors(s, {0.5, 0.9, 0.2, 0.99, 0.1});
  EXPECT_TRUE(m.settled);
  EXPECT_EQ(m.settling_time, 0.0);
  EXPECT_EQ(m.true_settling_time, 0.0);
  EXPECT_EQ(m.final_ring_error, 0.1);
}

TEST(SettlingTime, ErrorEqualToTolIsInsideTheBand) {
  const MetricSettings s = Settings(4);
  const Metrics m = RunErrors(s, {1.0, 1.0, 1.0, 1.0, 1.0});
  EXPECT_TRUE(m.settled);
  EXPECT_EQ(m.settling_time, 0.0);
}

TEST(SettlingTime, SettlesAtKnownIndex) {
  const MetricSettings s = Settings(4);
  // Last sample outside the band is k = 1, so settling happens at t_2 = 1.0.
  const Metrics m = RunErrors(s, {5.0, 4.0, 0.9, 0.8, 0.5});
  EXPECT_TRUE(m.settled);
  EXPECT_EQ(m.settling_time, 1.0);
}

TEST(SettlingTime, LeavingTheBandAgainMovesSettlingToTheLaterEntry) {
  const MetricSettings s = Settings(6);
  // Enters at k = 1, leaves at k = 3 (and 4), re-enters at k = 5 for good: t_5 = 2.5.
  const Metrics m = RunErrors(s, {5.0, 0.5, 0.5, 2.0, 1.2, 0.5, 0.5});
  EXPECT_TRUE(m.settled);
  EXPECT_EQ(m.settling_time, 2.5);
}

TEST(SettlingTime, SettlingExactlyAtTheLastSample) {
  const MetricSettings s = Settings(4);
  const Metrics m = RunErrors(s, {5.0, 5.0, 5.0, 5.0, 0.5});
  EXPECT_TRUE(m.settled);
  EXPECT_EQ(m.settling_time, 2.0);  // t_N = T: settled, and continuous with the formula at tol
}

// ---- overshoot ----------------------------------------------------------------------------

TEST(Overshoot, AxialAndRadialComponentsSeparately) {
  const MetricSettings s = Settings(4);
  MetricsAccumulator acc(s);
  // Axial starts negative and crosses to +1.5; radial starts positive and dips to -0.25.
  const double axial[] = {-4.0, -1.0, 1.5, 0.5, 0.0};
  const double radial[] = {3.0, 1.0, -0.25, -0.1, 0.0};
  for (long k = 0; k <= 4; ++k) {
    MetricSample m = Quiet(k);
    m.axial = axial[k];
    m.radial = radial[k];
    acc.Add(m);
  }
  const Metrics m = acc.Finish(Completed(s));
  EXPECT_EQ(m.overshoot_axial, 1.5);
  EXPECT_EQ(m.overshoot_radial, 0.25);
  EXPECT_EQ(m.overshoot, 1.5);
}

TEST(Overshoot, RadialDominates) {
  const MetricSettings s = Settings(3);
  MetricsAccumulator acc(s);
  const double axial[] = {2.0, 1.0, -0.5, 0.0};     // positive start, dips to -0.5
  const double radial[] = {-6.0, -1.0, 0.75, 0.0};  // negative start, rises to +0.75
  for (long k = 0; k <= 3; ++k) {
    MetricSample m = Quiet(k);
    m.axial = axial[k];
    m.radial = radial[k];
    acc.Add(m);
  }
  const Metrics m = acc.Finish(Completed(s));
  EXPECT_EQ(m.overshoot_axial, 0.5);
  EXPECT_EQ(m.overshoot_radial, 0.75);
  EXPECT_EQ(m.overshoot, 0.75);
}

TEST(Overshoot, ChannelStartingAtZeroHasNoOvershoot) {
  const MetricSettings s = Settings(4);
  const Metrics m =
      Feed(s, {0.0, 5.0, -5.0, 3.0, -2.0}, [](MetricSample* x, double v) { x->axial = v; });
  EXPECT_EQ(m.overshoot_axial, 0.0);
  const Metrics r =
      Feed(s, {0.0, -5.0, 5.0, 3.0, -2.0}, [](MetricSample* x, double v) { x->radial = v; });
  EXPECT_EQ(r.overshoot_radial, 0.0);
  EXPECT_EQ(r.overshoot, 0.0);
}

TEST(Overshoot, ChannelStartingNegative) {
  const MetricSettings s = Settings(4);
  // Never crosses: no overshoot, even though it moves away.
  const Metrics none =
      Feed(s, {-3.0, -2.0, -7.0, -0.5, 0.0}, [](MetricSample* x, double v) { x->axial = v; });
  EXPECT_EQ(none.overshoot_axial, 0.0);
  // Crosses to +2 then back.
  const Metrics some =
      Feed(s, {-3.0, 0.5, 2.0, -1.0, 0.25}, [](MetricSample* x, double v) { x->axial = v; });
  EXPECT_EQ(some.overshoot_axial, 2.0);
  EXPECT_EQ(some.overshoot, 2.0);
}

TEST(Overshoot, LastSampleCounts) {
  const MetricSettings s = Settings(3);
  const Metrics m =
      Feed(s, {4.0, 2.0, 1.0, -0.125}, [](MetricSample* x, double v) { x->radial = v; });
  EXPECT_EQ(m.overshoot_radial, 0.125);
}

// ---- saturation_duration ------------------------------------------------------------------

TEST(SaturationDuration, AnyAxisStrictAndOnlyBeforeN) {
  const MetricSettings s = Settings(5);  // ubar = (1, 2, 2)
  MetricsAccumulator acc(s);
  const Vec3 ud[] = {
      Vec3(1.5, 0.0, 0.0),    // k=0: x saturated
      Vec3(1.0, -2.0, 2.0),   // k=1: every axis exactly at its limit: not saturated
      Vec3(0.0, 0.0, -2.01),  // k=2: z saturated
      Vec3(-0.5, 1.9, 0.0),   // k=3: nothing
      Vec3(-3.0, 2.5, 9.0),   // k=4: all three saturated: counted once
      Vec3(50.0, 50.0, 50.0)  // k=5 = N: not counted
  };
  for (long k = 0; k <= 5; ++k) {
    MetricSample m = Quiet(k);
    m.ud = ud[k];
    acc.Add(m);
  }
  const Metrics m = acc.Finish(Completed(s));
  EXPECT_EQ(m.saturation_duration, 3 * 0.5);
}

TEST(SaturationDuration, PerAxisLimits) {
  MetricSettings s = Settings(2);
  s.ubar = Vec3(10.0, 5.0, 5.0);
  MetricsAccumulator acc(s);
  const Vec3 ud[] = {Vec3(6.0, 0.0, 4.9), Vec3(0.0, 5.5, 0.0), Vec3(0.0, 0.0, 0.0)};
  for (long k = 0; k <= 2; ++k) {
    MetricSample m = Quiet(k);
    m.ud = ud[k];
    acc.Add(m);
  }
  EXPECT_EQ(acc.Finish(Completed(s)).saturation_duration, 0.5);  // only k = 1 (y)
}

// ---- f2_oscillation_energy ----------------------------------------------------------------

TEST(F2Energy, NoSignChangeIsZero) {
  const MetricSettings s = Settings(4);
  EXPECT_EQ(RunF2(s, {3.0, 2.0, 1.0, 0.5, 2.0}).f2_oscillation_energy, 0.0);
  EXPECT_EQ(RunF2(s, {-3.0, -2.0, -1.0, -0.5, -9.0}).f2_oscillation_energy, 0.0);
}

TEST(F2Energy, CrossingAtKnownIndex) {
  const MetricSettings s = Settings(5);
  // First crossing between k = 1 and k = 2: c = 2; sum_{k=2}^{4} f2^2 = 1 + 9 + 4 = 14; the
  // sample k = N = 5 (f2 = 5) is excluded. Energy = 0.5 * 14 = 7.
  EXPECT_EQ(RunF2(s, {4.0, 2.0, -1.0, 3.0, -2.0, 5.0}).f2_oscillation_energy, 7.0);
}

TEST(F2Energy, TouchingZeroWithoutCrossingStartsTheCount) {
  const MetricSettings s = Settings(5);
  // f2 touches 0 at k = 2 and goes back up: the literal rule gives c = 2;
  // sum_{k=2}^{4} = 0 + 1 + 4 = 5, energy 2.5.
  EXPECT_EQ(RunF2(s, {4.0, 1.0, 0.0, 1.0, 2.0, 3.0}).f2_oscillation_energy, 2.5);
}

TEST(F2Energy, ZeroAtTheFirstSampleGivesCZero) {
  const MetricSettings s = Settings(3);
  // c = 0: sum_{k=0}^{2} = 0 + 1 + 4 = 5, energy 2.5.
  EXPECT_EQ(RunF2(s, {0.0, 1.0, 2.0, 3.0}).f2_oscillation_energy, 2.5);
}

TEST(F2Energy, FirstSampleIsNotComparedWithAnything) {
  const MetricSettings s = Settings(3);
  // k = 0 is negative, k = 1 positive: the crossing is at c = 1, so k = 0 is not summed:
  // sum_{k=1}^{2} = 4 + 9 = 13, energy 6.5.
  EXPECT_EQ(RunF2(s, {-1.0, 2.0, 3.0, 4.0}).f2_oscillation_energy, 6.5);
}

TEST(F2Energy, FirstCrossingAtTheLastSampleIsAnEmptySum) {
  const MetricSettings s = Settings(3);
  EXPECT_EQ(RunF2(s, {1.0, 1.0, 1.0, -1.0}).f2_oscillation_energy, 0.0);
}

TEST(F2Energy, SignChangeIsNotLostToProductUnderflow) {
  const MetricSettings s = Settings(3);
  // 1e-200 * -1e-200 underflows to -0 in floating point, yet the signs differ: c = 1.
  // sum_{k=1}^{2} = 1e-400 (-> 0) + 1 = 1, energy 0.5. (A floating product would find c = 3.)
  EXPECT_EQ(RunF2(s, {1e-200, -1e-200, -1.0, 2.0}).f2_oscillation_energy, 0.5);
}

// ---- further metrics ----------------------------------------------------------------------

TEST(FurtherMetrics, ControlEffortLeftRectangleAndPeakXi) {
  const MetricSettings s = Settings(3);
  MetricsAccumulator acc(s);
  const Vec3 u[] = {Vec3(1.0, 2.0, 2.0), Vec3(0.0, 0.0, 0.0), Vec3(3.0, 0.0, -4.0),
                    Vec3(100.0, 0.0, 0.0)};
  const Vec3 xi[] = {Vec3(0.0, 0.0, 0.0), Vec3(1.0, -2.0, 0.5), Vec3(3.0, 0.0, 0.0),
                     Vec3(0.0, -7.0, 0.0)};
  for (long k = 0; k <= 3; ++k) {
    MetricSample m = Quiet(k);
    m.u = u[k];
    m.xi = xi[k];
    acc.Add(m);
  }
  const Metrics m = acc.Finish(Completed(s));
  EXPECT_EQ(m.control_effort, 0.5 * (9.0 + 0.0 + 25.0));  // k = N excluded
  EXPECT_EQ(m.peak_xi, 7.0);                              // k = N included, |negative|
  EXPECT_EQ(m.t_end, s.T);
  EXPECT_EQ(m.termination, Termination::kCompleted);
}

TEST(FurtherMetrics, ResetForgetsEverything) {
  const MetricSettings s = Settings(2);
  MetricsAccumulator acc(s);
  auto feed = [&](double e) {
    for (long k = 0; k <= 2; ++k) {
      MetricSample m = Quiet(k);
      m.ring_error = e;
      m.axial = k == 0 ? -1.0 : 1.0;
      acc.Add(m);
    }
  };
  feed(5.0);
  const Metrics first = acc.Finish(Completed(s));
  EXPECT_FALSE(first.settled);
  acc.Reset();
  EXPECT_EQ(acc.samples(), 0);
  feed(0.5);
  const Metrics second = acc.Finish(Completed(s));
  EXPECT_TRUE(second.settled);
  EXPECT_EQ(second.settling_time, 0.0);
  EXPECT_EQ(second.overshoot_axial, 1.0);
}

// ---- divergence and non-finite values -----------------------------------------------------

void ExpectPenalty(const Metrics& m, const MetricSettings& s) {
  // T = 2, tol = 1, max_distance = 100, ubar = (1, 2, 2), max_internal = 1000.
  ASSERT_EQ(s.T, 2.0);
  EXPECT_TRUE(m.diverged);
  EXPECT_FALSE(m.settled);
  EXPECT_EQ(m.settling_time, 2.0 + 2.0 * 99.0);  // 200
  EXPECT_EQ(m.true_settling_time, 200.0);
  EXPECT_EQ(m.overshoot, 100.0);
  EXPECT_EQ(m.overshoot_axial, 100.0);
  EXPECT_EQ(m.overshoot_radial, 100.0);
  EXPECT_EQ(m.saturation_duration, 2.0);
  EXPECT_EQ(m.f2_oscillation_energy, 2.0e8);
  EXPECT_EQ(m.final_ring_error, 100.0);
  EXPECT_EQ(m.control_effort, 2.0 * 9.0);
  EXPECT_EQ(m.peak_xi, 1000.0);
  ExpectAllFinite(m);
}

TEST(Divergence, NonFiniteTerminationGetsThePenalty) {
  const MetricSettings s = Settings(4);
  MetricsAccumulator acc(s);
  // Two good samples (settled, quiet), then the simulator stopped.
  acc.Add(Quiet(0));
  acc.Add(Quiet(1));
  SimStatus st;
  st.termination = Termination::kNonFinite;
  st.steps = 1;
  st.t_end = 0.5;
  const Metrics m = acc.Finish(st);
  ExpectPenalty(m, s);
  EXPECT_EQ(m.termination, Termination::kNonFinite);
  EXPECT_EQ(m.t_end, 0.5);
}

TEST(Divergence, BoundTerminationsGetThePenaltyToo) {
  const MetricSettings s = Settings(4);
  for (Termination t : {Termination::kDistance, Termination::kSpeed, Termination::kInternal}) {
    MetricsAccumulator acc(s);
    acc.Add(Quiet(0));
    SimStatus st;
    st.termination = t;
    st.steps = 0;
    st.t_end = 0.0;
    const Metrics m = acc.Finish(st);
    ExpectPenalty(m, s);
    EXPECT_EQ(m.termination, t);
  }
}

TEST(Divergence, PenaltyOverflowIsClampedToFinite) {
  MetricSettings s = Settings(4);
  s.max_distance = 1e100;  // max_distance^4 overflows
  const Metrics m = MetricsAccumulator::Penalty(s, Termination::kDistance, 1.0);
  EXPECT_EQ(m.f2_oscillation_energy, std::numeric_limits<double>::max());
  EXPECT_EQ(m.overshoot, 1e100);
  ExpectAllFinite(m);
}

TEST(NonFinite, NaNInputOnACompletedRunGivesFinitePenalty) {
  const MetricSettings s = Settings(4);
  // A NaN in each field in turn; every run "completed" as far as the status says.
  for (int field = 0; field < 7; ++field) {
    MetricsAccumulator acc(s);
    for (long k = 0; k <= 4; ++k) {
      MetricSample m = Quiet(k);
      if (k == 2) {
        switch (field) {
          case 0:
            m.axial = kNaN;
            break;
          case 1:
            m.radial = kNaN;
            break;
          case 2:
            m.f2 = kNaN;
            break;
          case 3:
            m.ring_error = kNaN;
            break;
          case 4:
            m.ud = Vec3(0.0, kNaN, 0.0);
            break;
          case 5:
            m.u = Vec3(0.0, 0.0, std::numeric_limits<double>::infinity());
            break;
          case 6:
            m.xi = Vec3(kNaN, 0.0, 0.0);
            break;
        }
      }
      acc.Add(m);
    }
    const Metrics m = acc.Finish(Completed(s));
    SCOPED_TRACE(field);
    ExpectPenalty(m, s);
    EXPECT_EQ(m.termination, Termination::kNonFinite);
  }
}

TEST(NonFinite, NaNAtTheLastSampleOnly) {
  const MetricSettings s = Settings(2);
  MetricsAccumulator acc(s);
  acc.Add(Quiet(0));
  acc.Add(Quiet(1));
  MetricSample last = Quiet(2);
  last.ring_error = kNaN;  // would make settled/final_ring_error NaN if not caught
  acc.Add(last);
  const Metrics m = acc.Finish(Completed(s));
  EXPECT_TRUE(m.diverged);
  EXPECT_FALSE(m.settled);
  ExpectAllFinite(m);
}

TEST(NonFinite, IncompleteStreamOnACompletedStatusIsPenalised) {
  const MetricSettings s = Settings(4);
  MetricsAccumulator acc(s);
  acc.Add(Quiet(0));
  acc.Add(Quiet(1));
  const Metrics m = acc.Finish(Completed(s));  // claims k = 0..4, saw 0..1
  ExpectPenalty(m, s);
}

TEST(NonFinite, OutOfOrderSamplesAreAProgrammerError) {
  const MetricSettings s = Settings(2);
  MetricsAccumulator acc(s);
  acc.Add(Quiet(0));
  // Asserts in debug builds; in release the stream is marked invalid and penalised.
  EXPECT_DEBUG_DEATH(acc.Add(Quiet(2)), "");
#ifdef NDEBUG
  acc.Add(Quiet(2));
  EXPECT_TRUE(acc.Finish(Completed(s)).diverged);
#endif
}

// ---- settings, adapter and registry -------------------------------------------------------

TEST(Settings, MakeMetricSettingsReadsThePlant) {
  Plant plant;
  plant.ring.radius = 8.0;
  plant.sim.dt = 0.02;
  plant.sim.T = 10.0;
  plant.sim.max_distance = 123.0;
  plant.sim.max_internal = 456.0;
  plant.controller.ubar = Vec3(1.0, 2.0, 3.0);
  const MetricSettings s = MakeMetricSettings(plant, 0.25);
  EXPECT_EQ(s.dt, 0.02);
  EXPECT_EQ(s.T, 10.0);
  EXPECT_EQ(s.steps, 500);
  EXPECT_EQ(s.tol, 0.25);
  EXPECT_EQ(s.ubar, Vec3(1.0, 2.0, 3.0));
  EXPECT_EQ(s.max_distance, 123.0);
  EXPECT_EQ(s.max_internal, 456.0);
  // Default tolerance 0.05 * Rr = 0.4 for <= 0, NaN and inf.
  for (double t : {0.0, -1.0, kNaN, std::numeric_limits<double>::infinity()})
    EXPECT_EQ(MakeMetricSettings(plant, t).tol, 0.05 * 8.0) << t;
}

TEST(Adapter, ToMetricSampleUsesTheRingFrameChannels) {
  RingParams ring;
  ring.radius = 10.0;
  LeaderState leader;
  State x;
  x.xi = Vec3(0.1, -0.2, 0.3);
  Outputs out;
  out.ring.q = Vec3(1.0, 3.0, 4.0);  // rho = 5
  out.ring.f1 = 1.0;
  out.ring.f2 = 25.0 - 100.0;
  out.ud = Vec3(11.0, 0.0, -6.0);
  out.u = Vec3(10.0, 0.0, -5.0);
  const Sample sample{7, 0.07, leader, x, out, RingError(ring, out.ring.q)};
  const MetricSample m = ToMetricSample(sample, ring);
  EXPECT_EQ(m.k, 7);
  EXPECT_EQ(m.axial, 1.0);
  EXPECT_EQ(m.radial, -5.0);
  EXPECT_EQ(m.f2, -75.0);
  EXPECT_EQ(m.ring_error, std::sqrt(26.0));
  EXPECT_EQ(m.ud, out.ud);
  EXPECT_EQ(m.u, out.u);
  EXPECT_EQ(m.xi, x.xi);
}

TEST(Registry, NamesUnitsAndLookup) {
  const std::vector<std::string> expected = {
      "settling_time",    "overshoot",           "overshoot_axial",
      "overshoot_radial", "saturation_duration", "f2_oscillation_energy",
      "final_ring_error", "control_effort",      "peak_xi"};
  EXPECT_EQ(MetricNames(), expected);
  ASSERT_EQ(static_cast<int>(expected.size()), kNumMetrics);
  const char* units[] = {"s", "m", "m", "m", "s", "m^4 s", "m", "m^2/s^3", "m/s"};
  for (int i = 0; i < kNumMetrics; ++i) {
    EXPECT_EQ(MetricIndex(expected[i]), i);
    ASSERT_NE(MetricUnit(expected[i]), nullptr);
    EXPECT_STREQ(MetricUnit(expected[i]), units[i]) << expected[i];
  }
  EXPECT_EQ(MetricIndex("settled"), -1);
  EXPECT_EQ(MetricUnit("nope"), nullptr);

  Metrics m;
  m.settling_time = 1.0;
  m.overshoot = 2.0;
  m.overshoot_axial = 3.0;
  m.overshoot_radial = 4.0;
  m.saturation_duration = 5.0;
  m.f2_oscillation_energy = 6.0;
  m.final_ring_error = 7.0;
  m.control_effort = 8.0;
  m.peak_xi = 9.0;
  for (int i = 0; i < kNumMetrics; ++i) {
    double v = -1.0;
    EXPECT_TRUE(MetricValue(m, expected[i], &v));
    EXPECT_EQ(v, i + 1.0) << expected[i];
    EXPECT_EQ(MetricAt(m, i), i + 1.0);
  }
  double untouched = -1.0;
  EXPECT_FALSE(MetricValue(m, "Settling_time", &untouched));
  EXPECT_EQ(untouched, -1.0);
  EXPECT_EQ(MetricVector(m, {8, 0, 5}), (std::vector<double>{9.0, 1.0, 6.0}));
}

// ---- integration: the paper's case 2 ------------------------------------------------------

TEST(PaperCase2, SmoothApproachAsTheSpecClaims) {
  Plant plant;  // core's defaults are spec section 2's shared values
  Gains gains;  // mu1 = 10, mu2 = 2: case 2
  plant.follower.velocity = Vec3(25.0, 0.0, 0.0);
  ASSERT_EQ(plant.leader.params().position, Vec3(-300.0, -500.0, 1000.0));
  ASSERT_EQ(plant.leader.params().speed, 30.0);
  ASSERT_EQ(plant.follower.position, Vec3(-350.0, -520.0, 1010.0));
  ASSERT_EQ(plant.ring.radius, 10.0);
  ASSERT_EQ(plant.ring.center, Vec3(-10.0, 0.0, 0.0));
  ASSERT_EQ(plant.controller.ubar, Vec3(10.0, 5.0, 5.0));
  ASSERT_EQ(plant.sim.dt, 0.01);
  ASSERT_EQ(plant.sim.T, 60.0);
  ASSERT_EQ(gains.mu1, 10.0);
  ASSERT_EQ(gains.mu2, 2.0);
  ASSERT_EQ(gains.vref_max, kInf);

  MetricsAccumulator acc(MakeMetricSettings(plant, 0.0), plant.ring);
  const SimStatus status = Simulate(plant, gains, acc);
  ASSERT_FALSE(status.diverged());
  EXPECT_EQ(acc.samples(), 6001);
  const Metrics m = acc.Finish(status);
  std::printf(
      "case 2: settling_time %.6f s, overshoot %.3e m (axial %.3e, radial %.3e), saturation "
      "%.2f s, f2 energy %.3e m^4 s, final error %.3e m, control effort %.4f m^2/s^3, "
      "peak_xi %.6f m/s\n",
      m.settling_time, m.overshoot, m.overshoot_axial, m.overshoot_radial, m.saturation_duration,
      m.f2_oscillation_energy, m.final_ring_error, m.control_effort, m.peak_xi);

  EXPECT_FALSE(m.diverged);
  EXPECT_TRUE(m.settled);
  EXPECT_GT(m.settling_time, 0.0);
  EXPECT_LT(m.settling_time, 60.0);
  // "No sign change of f2, no overshoot." The axial channel q_x rises from -40 m to -0.33 m
  // and never reaches 0. The radial channel rho - Rr falls from +12.4 m exponentially (about
  // 0.5/s) and reaches the round-off floor of the ~1000 m positions near the end: its minimum,
  // measured with this build, is +3.5e-12 m at k = 5983, so both metrics come out exactly 0
  // here. A round-off-level sign flip of f2 elsewhere would give an energy of order
  // T*(2*Rr*1e-12)^2 ~ 1e-20 m^4 s and an overshoot of order 1e-12 m, so the assertions allow
  // round-off (and would still catch a wrong sign convention: 40 m or 12 m).
  EXPECT_LE(m.f2_oscillation_energy, 1e-12);
  EXPECT_LE(m.overshoot, 1e-9);
  EXPECT_EQ(m.overshoot_axial, 0.0);      // 0.33 m away from the target: robustly exact
  EXPECT_GE(m.saturation_duration, 0.3);  // "saturates only at the start, for about 1 s"
  EXPECT_LE(m.saturation_duration, 2.0);
  EXPECT_LE(m.final_ring_error, 0.05 * plant.ring.radius);
  ExpectAllFinite(m);

  // The same through SimulateMetrics(), and a rerun, give the same bits.
  const Metrics again = SimulateMetrics(plant, gains, 0.0);
  for (int i = 0; i < kNumMetrics; ++i) EXPECT_EQ(MetricAt(again, i), MetricAt(m, i)) << i;
}

}  // namespace
}  // namespace ringtune
