// Tests of objectives/metrics: the settings read from a plant, the sample adapter, the metric
// registry, and one run of the paper's case 2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "ringtune/core/simulate.h"
#include "ringtune/objectives/metrics.h"
#include "tests/objectives_signals.h"
#include "tests/core_scalar.h"

namespace ringtune {
namespace {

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
