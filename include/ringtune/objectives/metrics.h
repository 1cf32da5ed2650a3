/// \file
/// Streaming metrics of one closed-loop run (spec section 3).
///
/// A MetricsAccumulator sees the samples at the step boundaries t_k = k*dt, k = 0..N (N = T/dt),
/// one at a time, in order, and keeps O(1) state: no time series is stored and Add() allocates
/// nothing. Add() is the batched simulator's accumulation (objectives/lane_metrics.h) at width 1.
/// It is directly usable as the observer of Simulate():
///
/// \code
///   ringtune::MetricsAccumulator acc(ringtune::MakeMetricSettings(plant, tol), plant.ring);
///   const ringtune::SimStatus status = ringtune::Simulate(plant, gains, acc);
///   const ringtune::Metrics m = acc.Finish(status);
/// \endcode
///
/// The definitions, their edge cases and the divergence penalties are those of docs/model.md
/// ("Metrics"), stated there once. In short: a run with status.diverged() (non-finite state, or
/// a SimSettings bound left; the accumulator saw samples 0..status.steps only), and equally a
/// completed run whose samples or metrics contain a non-finite value, or whose sample stream was
/// not exactly k = 0..N in order, gets finite penalty values with diverged = true and
/// settled = false, so no metric is ever NaN or infinite. All sums are in index order, then
/// multiplied by dt once, so a rerun is bit-identical.
#pragma once

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "ringtune/core/model.h"
#include "ringtune/core/ring.h"
#include "ringtune/core/simulate.h"
#include "ringtune/core/types.h"
#include "ringtune/objectives/totals.h"

namespace ringtune {

/// What the metrics need from one sample at a step boundary, in the ring's frame.
struct MetricSample {
  long k = 0;               ///< step index, t_k = k*dt
  double axial = 0.0;       ///< axial channel q_x, m
  double radial = 0.0;      ///< radial channel rho - Rr, rho = sqrt(q_y^2 + q_z^2), m
  double f2 = 0.0;          ///< q_y^2 + q_z^2 - Rr^2, m^2
  double ring_error = 0.0;  ///< e = sqrt(q_x^2 + (rho - Rr)^2), m
  Vec3 ud = Vec3::Zero();   ///< designed (unsaturated) control u_d, m/s^2
  Vec3 u = Vec3::Zero();    ///< saturated control u, m/s^2
  Vec3 xi = Vec3::Zero();   ///< anti-windup state xi, m/s
};

/// Adapts core's Sample; ring supplies Rr for the radial channel.
MetricSample ToMetricSample(const Sample& s, const RingParams& ring);

/// The constants the metrics depend on, for one scenario.
struct MetricSettings {
  double dt = 0.01;           ///< step, s
  double T = 60.0;            ///< horizon, s
  long steps = 6000;          ///< N = T/dt, the index of the last sample
  double tol = 0.5;           ///< settling band on the ring error, m (> 0)
  Vec3 ubar{10.0, 5.0, 5.0};  ///< per-axis acceleration limits, m/s^2
  double max_distance = 1e5;  ///< divergence bound on |p_f - p_l|, m (penalty scale)
  double max_internal = 1e9;  ///< divergence bound on |xi_i|, m/s (penalty scale)
};

/// Settings of a plant. settle_tol <= 0 or non-finite (NaN, inf) selects the default
/// 0.05*Rr, m.
MetricSettings MakeMetricSettings(const Plant& plant, double settle_tol);

/// The metrics of one run. Every double is finite.
struct Metrics {
  double settling_time = 0.0;          ///< objective value, s (true settling time iff settled)
  bool settled = false;                ///< e(T) <= tol on a non-diverged run
  double true_settling_time = 0.0;     ///< s; == settling_time (never NaN: read `settled`)
  double overshoot = 0.0;              ///< max of the two components, m
  double overshoot_axial = 0.0;        ///< excursion of q_x past 0, m
  double overshoot_radial = 0.0;       ///< excursion of rho - Rr past 0, m
  double saturation_duration = 0.0;    ///< s
  double f2_oscillation_energy = 0.0;  ///< m^4 s
  double final_ring_error = 0.0;       ///< e(T), m
  double control_effort = 0.0;         ///< dt * sum_{k<N} |u|^2, m^2/s^3
  double peak_xi = 0.0;                ///< max_k max_i |xi_i|, m/s
  bool diverged = false;               ///< penalty values are in force
  /// The simulator's termination; kNonFinite also when a completed run produced a non-finite
  /// sample or metric, or an invalid sample stream.
  Termination termination = Termination::kCompleted;
  double t_end = 0.0;  ///< time of the last observed sample, s
};

/// Streams the samples of one run into Metrics. Not thread-safe; one per run (or Reset()).
class MetricsAccumulator {
 public:
  /// For Add() only: operator()(const Sample&) then marks the stream invalid.
  explicit MetricsAccumulator(const MetricSettings& settings);
  /// For Add() and for use as a Simulate() observer; ring gives Rr (a copy is kept).
  MetricsAccumulator(const MetricSettings& settings, const RingParams& ring);

  /// Forgets every sample, keeping the settings and ring.
  void Reset();

  /// The next sample; must be k = 0, 1, ..., N in order. O(1), allocation-free.
  void Add(const MetricSample& s);

  /// Simulate() observer: Add(ToMetricSample(s, ring)).
  void operator()(const Sample& s);

  /// The metrics of the samples seen, given how the run ended. status.steps must be the last
  /// k added; a completed run must have delivered k = 0..N.
  Metrics Finish(const SimStatus& status) const;

  /// The penalty Metrics of a diverged run (the table at the top of this file).
  static Metrics Penalty(const MetricSettings& settings, Termination termination, double t_end);

  /// The Metrics of a run from its totals (a lane of the batched simulator) and SimStatus,
  /// finished exactly as Finish() would.
  static Metrics FromTotals(const MetricSettings& settings, const SimStatus& status,
                            const MetricTotals& totals);

  /// The settings the accumulator was built with.
  const MetricSettings& settings() const { return settings_; }
  long samples() const { return count_; }  ///< number of samples added

 private:
  MetricSettings settings_;
  RingParams ring_;
  bool has_ring_ = false;

  long count_ = 0;         // samples added; the next expected k
  bool stream_ok_ = true;  // every k was in sequence, and operator() had a ring
  MetricTotals totals_;    // the running totals (objectives/lane_metrics.h, Accumulate)
};

/// Simulates plant with gains, streaming into a MetricsAccumulator, and returns its metrics.
/// settle_tol as for MakeMetricSettings().
Metrics SimulateMetrics(const Plant& plant, const Gains& gains, double settle_tol);

// ---- Metric registry: names, units and lookup by name or index ----------------------------

/// Number of registered scalar metrics.
constexpr int kNumMetrics = 9;

/// The metric names, in registry (index) order: settling_time, overshoot, overshoot_axial,
/// overshoot_radial, saturation_duration, f2_oscillation_energy, final_ring_error,
/// control_effort, peak_xi.
const std::vector<std::string>& MetricNames();

/// Index of a metric name in MetricNames(), or -1 if unknown.
int MetricIndex(std::string_view name);

/// The batch-level metric beside the per-scenario registry: the share of a batch's scenarios
/// that settled, in [0, 1], a plain mean over the batch. It can be a tuner objective (where it
/// is maximised) or constraint, and has the index kSettledFraction.
constexpr int kSettledFraction = kNumMetrics;
/// The name of kSettledFraction in configs and reports.
inline constexpr const char* kSettledFractionName = "settled_fraction";

/// MetricIndex(name), or kSettledFraction for "settled_fraction"; -1 if neither.
int TunerMetricIndex(std::string_view name);

/// The metric with registry index i. @pre 0 <= i < kNumMetrics (asserted; 0 otherwise).
double MetricAt(const Metrics& m, int index);

/// Writes the named metric to *out; false (and *out untouched) if the name is unknown.
bool MetricValue(const Metrics& m, std::string_view name, double* out);

/// The metrics with the given registry indices, in that order. @pre every index is valid.
std::vector<double> MetricVector(const Metrics& m, const std::vector<int>& indices);

/// The unit of a metric ("s", "m", "m^4 s", "m^2/s^3", "m/s"), or nullptr if unknown.
const char* MetricUnit(std::string_view name);

}  // namespace ringtune
