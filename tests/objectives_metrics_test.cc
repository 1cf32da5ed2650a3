// Tests of objectives/metrics on hand-made signals with hand-computed answers: settling time,
// overshoot, saturation duration, f2 oscillation energy, control effort and peak xi, and Reset().
#include <gtest/gtest.h>

#include <vector>

#include "ringtune/objectives/metrics.h"
#include "tests/objectives_signals.h"

namespace ringtune {
namespace {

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

}  // namespace
}  // namespace ringtune
