// Tests of objectives/metrics: the divergence penalty of every termination, and NaN, infinite,
// incomplete and out-of-order sample streams.
#include <gtest/gtest.h>

#include <limits>

#include "ringtune/core/simulate.h"
#include "ringtune/objectives/metrics.h"
#include "tests/objectives_signals.h"

namespace ringtune {
namespace {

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

}  // namespace
}  // namespace ringtune
