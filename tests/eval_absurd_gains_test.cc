// Absurd gains: every gain over 1e-9 .. 1e9, one at a time (the others at the paper's values)
// and in all-extreme combinations, on the paper's case 2 plant with T = 10 s. Whatever the
// gains, every metric must be finite, and a run either completes or is flagged diverged with
// exactly the documented penalty values (README "Divergence", objectives/metrics.h).
//
// The termination of every diverged run is printed, so the test's output documents which gains
// break the loop and how.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "ringtune/eval/batch.h"
#include "ringtune/config/config.h"

namespace ringtune {
namespace {

const double kDecades[] = {1e-9, 1e-6, 1e-3, 1.0, 1e3, 1e6, 1e9};

const Config& PaperCase2() {
  static const Config config = LoadConfig("builtin:paper_case2_damped", {"sim.T=10"});
  return config;
}

std::string Describe(const Gains& g) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "mu1=%g mu2=%g k=%g k2=%g k3=%g vref_max=%g", g.mu1, g.mu2,
                g.k, g.k2, g.k3, g.vref_max);
  return buf;
}

struct Outcome {
  bool diverged = false;
  Termination termination = Termination::kCompleted;
  double t_end = 0.0;
};

/// Evaluates `gains` on the batch and checks the contract; returns what happened.
Outcome CheckGains(const Batch& batch, const Gains& gains) {
  const Config& config = PaperCase2();
  SCOPED_TRACE(Describe(gains));
  const Evaluation e = Evaluate(batch, config.aggregation, gains, 1);
  EXPECT_EQ(e.per_scenario.size(), 1u);
  const Metrics& m = e.per_scenario.at(0);
  for (int i = 0; i < kNumMetrics; ++i) {
    EXPECT_TRUE(std::isfinite(MetricAt(m, i))) << MetricNames()[i] << " = " << MetricAt(m, i);
    EXPECT_GE(MetricAt(m, i), 0.0) << MetricNames()[i];
    EXPECT_TRUE(std::isfinite(e.aggregate.at(i))) << "aggregate " << MetricNames()[i];
  }
  EXPECT_TRUE(std::isfinite(m.true_settling_time));
  EXPECT_TRUE(std::isfinite(m.t_end));

  const double T = config.sim.T;
  const double tol = SettleTolerance(config, config.ring.radius);
  const double d = config.sim.max_distance;
  if (m.diverged) {
    // README "Divergence": the penalties, written out from the documented formulas.
    EXPECT_NE(m.termination, Termination::kCompleted);
    EXPECT_FALSE(m.settled);
    EXPECT_EQ(m.settling_time, T + T * (d - tol) / tol);
    EXPECT_EQ(m.true_settling_time, m.settling_time);
    EXPECT_EQ(m.overshoot, d);
    EXPECT_EQ(m.overshoot_axial, d);
    EXPECT_EQ(m.overshoot_radial, d);
    EXPECT_EQ(m.final_ring_error, d);
    EXPECT_EQ(m.saturation_duration, T);
    EXPECT_EQ(m.f2_oscillation_energy, T * (d * d) * (d * d));
    EXPECT_EQ(m.control_effort, T * config.controller.ubar.squaredNorm());
    EXPECT_EQ(m.peak_xi, config.sim.max_internal);
    EXPECT_EQ(e.diverged, 1);
    EXPECT_LE(m.t_end, T);
  } else {
    EXPECT_EQ(m.termination, Termination::kCompleted);
    EXPECT_EQ(m.t_end, T);
    EXPECT_LE(m.saturation_duration, T);
    EXPECT_LE(m.peak_xi, config.sim.max_internal);
    EXPECT_LE(m.overshoot, d);
    if (m.settled) {
      EXPECT_LE(m.settling_time, T);
      EXPECT_LE(m.final_ring_error, tol);
    } else {
      // The documented non-settled value.
      EXPECT_EQ(m.settling_time, T + T * (m.final_ring_error - tol) / tol);
    }
    EXPECT_EQ(e.diverged, 0);
  }
  Outcome o;
  o.diverged = m.diverged;
  o.termination = m.termination;
  o.t_end = m.t_end;
  return o;
}

void Report(const Gains& g, const Outcome& o, int* diverged) {
  if (!o.diverged) return;
  ++*diverged;
  std::printf("  diverged: %-70s %-10s at t = %.2f s\n", Describe(g).c_str(),
              TerminationName(o.termination), o.t_end);
}

TEST(AbsurdGainsTest, EveryGainOverTheDecadesGivesFiniteMetricsOrThePenalty) {
  const auto start = std::chrono::steady_clock::now();
  const Config& config = PaperCase2();
  ASSERT_EQ(config.sim.T, 10.0);
  const Batch batch(config);
  ASSERT_EQ(batch.size(), 1u);
  const Gains paper = config.gains;
  ASSERT_EQ(paper.mu1, 10.0);
  ASSERT_TRUE(std::isinf(paper.vref_max));

  int runs = 0, diverged = 0;
  for (int i = 0; i < kNumGains; ++i) {
    std::vector<double> values(std::begin(kDecades), std::end(kDecades));
    if (i == 1 || i == 4) values.insert(values.begin(), 0.0);  // mu2 and k3 may be 0
    for (const double v : values) {
      Gains g = paper;
      SetGain(&g, i, v);
      Report(g, CheckGains(batch, g), &diverged);
      ++runs;
    }
  }

  // All-extreme combinations: every corner of {1e-9, 1e9}^5 over mu1, mu2, k, k2, k3, without
  // a v_ref cap and with the tightest and the loosest cap.
  for (const double cap : {std::numeric_limits<double>::infinity(), 1e-9, 1e9}) {
    for (int corner = 0; corner < 32; ++corner) {
      Gains g = paper;
      for (int i = 0; i < 5; ++i) SetGain(&g, i, (corner >> i) & 1 ? 1e9 : 1e-9);
      g.vref_max = cap;
      Report(g, CheckGains(batch, g), &diverged);
      ++runs;
    }
  }
  // The gradient family at the extremes (mu2 = 0, k3 = 0).
  for (const double big : {1e-9, 1e9}) {
    Gains g;
    g.mu1 = g.k = g.k2 = big;
    g.mu2 = g.k3 = 0.0;
    Report(g, CheckGains(batch, g), &diverged);
    ++runs;
  }

  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("  %d runs, %d diverged, %.2f s\n", runs, diverged, seconds);
}

}  // namespace
}  // namespace ringtune
