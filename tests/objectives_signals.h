// Shared by the tests of objectives/metrics (objectives_*_test.cc): settings whose values are
// exact in binary, a completed status, a quiet sample, and the check that every metric is finite.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ringtune/core/simulate.h"
#include "ringtune/objectives/metrics.h"

namespace ringtune {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// dt = 0.5 and small integers keep every expected value exact in binary.
inline MetricSettings Settings(long steps) {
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

inline SimStatus Completed(const MetricSettings& s) {
  SimStatus st;
  st.termination = Termination::kCompleted;
  st.steps = s.steps;
  st.t_end = s.T;
  return st;
}

// A quiet sample: on the ring, nothing saturated, f2 > 0 so no oscillation is triggered.
inline MetricSample Quiet(long k) {
  MetricSample m;
  m.k = k;
  m.axial = 0.0;
  m.radial = 0.0;
  m.f2 = 1.0;
  m.ring_error = 0.0;
  return m;
}

inline void ExpectAllFinite(const Metrics& m) {
  for (int i = 0; i < kNumMetrics; ++i) EXPECT_TRUE(std::isfinite(MetricAt(m, i))) << i;
  EXPECT_TRUE(std::isfinite(m.true_settling_time));
  EXPECT_TRUE(std::isfinite(m.t_end));
}

}  // namespace
}  // namespace ringtune
