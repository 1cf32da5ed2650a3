// Convergence in the step: the paper configs' metrics at dt = 0.01 s (their own) and at
// dt = 0.0025 s agree, so the tuned objectives are properties of the closed loop, not of the
// integrator.
//
// Bounds:
//   - every metric: relative difference <= 2 % of the larger magnitude, or an absolute floor
//     for values that are (near) zero, per metric below;
//   - durations: saturation_duration, and settling_time when both runs settled, within
//     2*dt = 0.02 s (they are counts of samples: one sample of the coarse grid is 0.01 s);
//   - settled and diverged agree.
//
// Absolute floors (only decisive when a metric is ~0, e.g. case 2's overshoot and f2 energy,
// which are exactly 0 at both steps):
//   overshoot*             1e-3 m       (1 mm = 1e-4 Rr, far below any tuning decision)
//   final_ring_error       1e-3 m
//   f2_oscillation_energy  1 m^4 s      (f2 ~ 0.1 m^2, i.e. a ring error ~ 5 mm at Rr = 10,
//                                        sustained for 100 s; case 1 and the sturn are ~1e4)
//   control_effort         1e-2 m^2/s^3
//   peak_xi                1e-3 m/s
//   settling_time, saturation_duration: none beyond the 0.02 s duration bound.
//
// The differences at the two steps (|a - b|, relative), which the tolerances above cover:
//   case1 settling 32.5/32.495 (0.005 s), saturation 6.4/6.4025 (0.0025 s), effort 4.5e-4,
//         f2 energy 7.0e-5, overshoot 6.1e-6, others < 3e-5;
//   case2 settling 33.5/33.4925 (0.0075 s), saturation 1.03/1.0275 (0.0025 s), effort 3.4e-3,
//         overshoot and f2 energy exactly 0 at both steps, others < 3e-6;
//   sturn not settled (e(T) = 1.17 m > tol 0.5 m): penalised settling_time 280.925 at both
//         (1.3e-7), saturation 2.75/2.7475 (0.0025 s), effort 8.3e-4, f2 energy 7.7e-5.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "ringtune/eval/batch.h"
#include "ringtune/config/config.h"

namespace ringtune {
namespace {

Metrics BaseMetrics(const std::string& source, const std::vector<std::string>& sets) {
  const Config c = LoadConfig(source, sets);
  const Batch batch(c);
  EXPECT_EQ(batch.size(), 1u);  // the paper configs are their base scenario only
  return Evaluate(batch, c.aggregation, c.gains, 1).per_scenario.at(0);
}

double AbsoluteFloor(const std::string& metric) {
  if (metric == "f2_oscillation_energy") return 1.0;
  if (metric == "control_effort") return 1e-2;
  if (metric == "settling_time" || metric == "saturation_duration") return 0.0;
  return 1e-3;  // overshoot*, final_ring_error (m), peak_xi (m/s)
}

class DtConvergence : public ::testing::TestWithParam<const char*> {};

TEST_P(DtConvergence, MetricsAgreeAtAQuarterOfTheStep) {
  const std::string source = std::string("builtin:") + GetParam();
  const Config coarse_config = LoadConfig(source);
  ASSERT_EQ(coarse_config.sim.dt, 0.01);
  const Metrics a = BaseMetrics(source, {});
  const Metrics b = BaseMetrics(source, {"sim.dt=0.0025"});
  ASSERT_EQ(LoadConfig(source, {"sim.dt=0.0025"}).sim.dt, 0.0025);
  EXPECT_NE(a.control_effort, b.control_effort);  // the two runs really used different steps
  const double duration_bound = 2 * coarse_config.sim.dt;

  ASSERT_FALSE(a.diverged);
  ASSERT_FALSE(b.diverged);
  EXPECT_EQ(a.settled, b.settled);
  EXPECT_EQ(a.t_end, b.t_end);

  for (int m = 0; m < kNumMetrics; ++m) {
    const std::string& name = MetricNames()[m];
    const double x = MetricAt(a, m), y = MetricAt(b, m);
    const double diff = std::fabs(x - y);
    const double scale = std::max(std::fabs(x), std::fabs(y));
    const double rel = scale > 0 ? diff / scale : 0.0;
    std::printf("  %-22s %-22s dt=0.01: %-14.10g dt=0.0025: %-14.10g |diff| %-10.3g rel %.3g\n",
                GetParam(), name.c_str(), x, y, diff, rel);
    const bool duration =
        name == "saturation_duration" || (name == "settling_time" && a.settled && b.settled);
    if (duration) {
      EXPECT_LE(diff, duration_bound) << name << ": " << x << " vs " << y;
    } else {
      EXPECT_LE(diff, std::max(0.02 * scale, AbsoluteFloor(name)))
          << name << ": " << x << " vs " << y << " (relative " << rel << ")";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(PaperConfigs, DtConvergence,
                         ::testing::Values("paper_case1_gradient", "paper_case2_damped",
                                           "paper_sturn"),
                         [](const auto& info) { return std::string(info.param); });

// What the bounds above rely on, pinned so a change is noticed rather than absorbed by a floor.
TEST(DtConvergenceFacts, Case2HasNoOscillationOrOvershootAtEitherStep) {
  for (const char* dt : {"sim.dt=0.01", "sim.dt=0.0025"}) {
    SCOPED_TRACE(dt);
    const Metrics m = BaseMetrics("builtin:paper_case2_damped", {dt});
    EXPECT_EQ(m.f2_oscillation_energy, 0.0);
    EXPECT_EQ(m.overshoot, 0.0);
    EXPECT_TRUE(m.settled);
  }
}

TEST(DtConvergenceFacts, Case1OscillatesAndSettlesAtBothSteps) {
  for (const char* dt : {"sim.dt=0.01", "sim.dt=0.0025"}) {
    SCOPED_TRACE(dt);
    const Metrics m = BaseMetrics("builtin:paper_case1_gradient", {dt});
    EXPECT_GT(m.f2_oscillation_energy, 1000.0);
    EXPECT_GT(m.overshoot, 1.0);
    EXPECT_TRUE(m.settled);
  }
}

TEST(DtConvergenceFacts, SturnDoesNotSettleWithinItsHorizon) {
  // Its settling_time is the penalised T + T*(e(T) - tol)/tol, compared relatively above.
  for (const char* dt : {"sim.dt=0.01", "sim.dt=0.0025"}) {
    SCOPED_TRACE(dt);
    const Metrics m = BaseMetrics("builtin:paper_sturn", {dt});
    EXPECT_FALSE(m.settled);
    EXPECT_GT(m.settling_time, 120.0);
    EXPECT_NEAR(m.settling_time, 120.0 + 120.0 * (m.final_ring_error - 0.5) / 0.5, 1e-9);
  }
}

}  // namespace
}  // namespace ringtune
