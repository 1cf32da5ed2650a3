// Analytic tuning problems shared by the tune and report tests (no simulation).
//
// The analytic problem (gains mu1, k2 searched, linear scale; mu2, k, k3 fixed):
//   settling_time(x) = (mu1 - 7)^2 + (k2 - 3)^2 + 1     minimum 1 at (7, 3)
//   saturation_duration(x) = mu1                         (for the constraint tests)
// The baseline (10, 2) scores 11, so the scalarised value is f/11 * (1 + rho).
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "ringtune/eval/batch.h"
#include "ringtune/objectives/metrics.h"

namespace ringtune {
namespace {

const int kSettling = MetricIndex("settling_time");
const int kOvershoot = MetricIndex("overshoot");
const int kSaturation = MetricIndex("saturation_duration");

/// A tuner section over mu1 in [mu1_min, mu1_max] and k2 in [0.5, 10], others fixed.
std::string TunerJson(const std::string& algorithm, long budget, const std::string& extra,
                      double mu1_min = 1.0, double mu1_max = 20.0,
                      const std::string& baseline = R"({"mu1": 10, "mu2": 2, "k": 0.5, "k2": 2, "k3": 1})") {
  char buf[2048];
  std::snprintf(buf, sizeof buf, R"({
    "tuner": {
      "bounds": {"mu1": {"min": %.17g, "max": %.17g, "log": false},
                 "k2": {"min": 0.5, "max": 10, "log": false}},
      "fixed": {"mu2": 2, "k": 0.5, "k3": 1},
      "baseline": %s,
      "drivers": ["nlopt"],
      "nlopt": {"algorithm": "%s"},
      "budget": %ld,
      "seed": 3%s
    }
  })",
                mu1_min, mu1_max, baseline.c_str(), algorithm.c_str(), budget, extra.c_str());
  return buf;
}

Evaluation Quadratic(const Gains& g, bool want_residuals) {
  Evaluation e;
  e.aggregate.assign(kNumMetrics, 0.0);
  const double a = g.mu1 - 7.0, b = g.k2 - 3.0;
  e.aggregate[kSettling] = a * a + b * b + 1.0;
  e.aggregate[kSaturation] = g.mu1;
  e.settled = 1;
  if (want_residuals) e.residuals = {a, b};
  return e;
}

/// Quadratic() as a TuningProblem evaluator that counts its calls in *calls, and those that ask
/// for residuals in *residual_calls (if given).
inline auto CountingQuadratic(long* calls, long* residual_calls = nullptr) {
  return [calls, residual_calls](const Gains& g, bool want) {
    ++*calls;
    if (want && residual_calls != nullptr) ++*residual_calls;
    return Quadratic(g, want);
  };
}

/// The gains' bit patterns in registry order: equal iff the gains are the same doubles.
inline std::vector<std::uint64_t> BitsOf(const Gains& g) {
  std::vector<std::uint64_t> b(kNumGains);
  for (int i = 0; i < kNumGains; ++i) {
    const double x = GainAt(g, i);
    std::memcpy(&b[i], &x, sizeof x);
  }
  return b;
}

}  // namespace
}  // namespace ringtune
