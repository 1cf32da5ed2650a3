#include "ringtune/objectives/metrics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace ringtune {
namespace {

constexpr double kLargestFinite = std::numeric_limits<double>::max();

/// x if finite, else the largest finite double (a penalty must never be NaN or inf).
double FiniteOrLargest(double x) { return std::isfinite(x) ? x : kLargestFinite; }

bool AllFinite(const Metrics& m) {
  return std::isfinite(m.settling_time) && std::isfinite(m.true_settling_time) &&
         std::isfinite(m.overshoot) && std::isfinite(m.overshoot_axial) &&
         std::isfinite(m.overshoot_radial) && std::isfinite(m.saturation_duration) &&
         std::isfinite(m.f2_oscillation_energy) && std::isfinite(m.final_ring_error) &&
         std::isfinite(m.control_effort) && std::isfinite(m.peak_xi) && std::isfinite(m.t_end);
}

const char* const kMetricUnits[kNumMetrics] = {"s",     "m", "m",       "m",  "s",
                                               "m^4 s", "m", "m^2/s^3", "m/s"};

}  // namespace

MetricSettings MakeMetricSettings(const Plant& plant, double settle_tol) {
  MetricSettings s;
  s.dt = plant.sim.dt;
  s.T = plant.sim.T;
  s.steps = plant.sim.Steps();
  s.tol = (settle_tol > 0.0 && std::isfinite(settle_tol)) ? settle_tol : 0.05 * plant.ring.radius;
  s.ubar = plant.controller.ubar;
  s.max_distance = plant.sim.max_distance;
  s.max_internal = plant.sim.max_internal;
  return s;
}

MetricsAccumulator::MetricsAccumulator(const MetricSettings& settings)
    : settings_(settings), has_ring_(false) {}

MetricsAccumulator::MetricsAccumulator(const MetricSettings& settings, const RingParams& ring)
    : settings_(settings), ring_(ring), has_ring_(true) {}

void MetricsAccumulator::Reset() {
  count_ = 0;
  stream_ok_ = true;
  all_finite_ = true;
  last_outside_ = -1;
  final_error_ = 0.0;
  axial0_ = 0.0;
  radial0_ = 0.0;
  axial_excursion_ = 0.0;
  radial_excursion_ = 0.0;
  saturated_ = 0;
  prev_f2_ = 0.0;
  oscillating_ = false;
  f2_sum_ = 0.0;
  effort_sum_ = 0.0;
  peak_xi_ = 0.0;
}

Metrics MetricsAccumulator::Penalty(const MetricSettings& settings, Termination termination,
                                    double t_end) {
  const double T = settings.T;
  const double tol = settings.tol;
  const double d = settings.max_distance;
  Metrics m;
  m.settling_time = FiniteOrLargest(T + T * (d - tol) / tol);
  m.settled = false;
  m.true_settling_time = m.settling_time;
  m.overshoot = FiniteOrLargest(d);
  m.overshoot_axial = m.overshoot;
  m.overshoot_radial = m.overshoot;
  m.saturation_duration = FiniteOrLargest(T);
  m.f2_oscillation_energy = FiniteOrLargest(T * (d * d) * (d * d));
  m.final_ring_error = m.overshoot;
  m.control_effort = FiniteOrLargest(T * settings.ubar.squaredNorm());
  m.peak_xi = FiniteOrLargest(settings.max_internal);
  m.diverged = true;
  m.termination = termination;
  m.t_end = std::isfinite(t_end) ? t_end : 0.0;
  return m;
}

Metrics MetricsAccumulator::Finish(const SimStatus& status) const {
  const MetricSettings& st = settings_;
  if (status.diverged()) return Penalty(st, status.termination, status.t_end);

  // A completed run must have delivered exactly k = 0..N, all finite.
  const bool complete = count_ == st.steps + 1 && status.steps == st.steps;
  if (!stream_ok_ || !all_finite_ || !complete)
    return Penalty(st, Termination::kNonFinite, status.t_end);

  const double dt = st.dt;
  const double T = st.T;
  const double tol = st.tol;
  Metrics m;
  m.settled = final_error_ <= tol;
  m.settling_time =
      m.settled ? static_cast<double>(last_outside_ + 1) * dt : T + T * (final_error_ - tol) / tol;
  m.true_settling_time = m.settling_time;
  m.overshoot_axial = axial_excursion_;
  m.overshoot_radial = radial_excursion_;
  m.overshoot = std::max(axial_excursion_, radial_excursion_);
  m.saturation_duration = dt * static_cast<double>(saturated_);
  m.f2_oscillation_energy = dt * f2_sum_;
  m.final_ring_error = final_error_;
  m.control_effort = dt * effort_sum_;
  m.peak_xi = peak_xi_;
  m.diverged = false;
  m.termination = Termination::kCompleted;
  m.t_end = status.t_end;
  if (!AllFinite(m)) return Penalty(st, Termination::kNonFinite, status.t_end);
  return m;
}

Metrics MetricsAccumulator::FinishLane(const MetricSettings& settings, const LaneResult& r) {
  MetricsAccumulator acc(settings);
  acc.count_ = r.count;
  acc.stream_ok_ = true;
  acc.all_finite_ = r.all_finite;
  acc.last_outside_ = r.last_outside;
  acc.final_error_ = r.final_error;
  acc.axial0_ = r.axial0;
  acc.radial0_ = r.radial0;
  acc.axial_excursion_ = r.axial_excursion;
  acc.radial_excursion_ = r.radial_excursion;
  acc.saturated_ = r.saturated;
  acc.prev_f2_ = r.prev_f2;
  acc.oscillating_ = r.oscillating;
  acc.f2_sum_ = r.f2_sum;
  acc.effort_sum_ = r.effort_sum;
  acc.peak_xi_ = r.peak_xi;
  SimStatus status;
  status.termination = static_cast<Termination>(r.termination);
  status.steps = r.steps;
  status.t_end = r.t_end;
  return acc.Finish(status);
}

Metrics SimulateMetrics(const Plant& plant, const Gains& gains, double settle_tol) {
  MetricsAccumulator acc(MakeMetricSettings(plant, settle_tol), plant.ring);
  const SimStatus status = Simulate(plant, gains, acc);
  return acc.Finish(status);
}

const std::vector<std::string>& MetricNames() {
  static const std::vector<std::string> names = {
      "settling_time",    "overshoot",           "overshoot_axial",
      "overshoot_radial", "saturation_duration", "f2_oscillation_energy",
      "final_ring_error", "control_effort",      "peak_xi"};
  return names;
}

int MetricIndex(std::string_view name) {
  const std::vector<std::string>& names = MetricNames();
  for (int i = 0; i < kNumMetrics; ++i) {
    if (names[static_cast<size_t>(i)] == name) return i;
  }
  return -1;
}

int TunerMetricIndex(std::string_view name) {
  if (name == kSettledFractionName) return kSettledFraction;
  return MetricIndex(name);
}

double MetricAt(const Metrics& m, int index) {
  switch (index) {
    case 0:
      return m.settling_time;
    case 1:
      return m.overshoot;
    case 2:
      return m.overshoot_axial;
    case 3:
      return m.overshoot_radial;
    case 4:
      return m.saturation_duration;
    case 5:
      return m.f2_oscillation_energy;
    case 6:
      return m.final_ring_error;
    case 7:
      return m.control_effort;
    case 8:
      return m.peak_xi;
    default:
      assert(false && "metric index out of range");
      return 0.0;
  }
}

bool MetricValue(const Metrics& m, std::string_view name, double* out) {
  const int i = MetricIndex(name);
  if (i < 0) return false;
  *out = MetricAt(m, i);
  return true;
}

std::vector<double> MetricVector(const Metrics& m, const std::vector<int>& indices) {
  std::vector<double> v;
  v.reserve(indices.size());
  for (int i : indices) v.push_back(MetricAt(m, i));
  return v;
}

const char* MetricUnit(std::string_view name) {
  const int i = MetricIndex(name);
  return i < 0 ? nullptr : kMetricUnits[i];
}

}  // namespace ringtune
