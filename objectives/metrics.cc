#include "ringtune/objectives/metrics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "core/lane_setup.h"
#include "objectives/lane_metrics.h"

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

/// The registry: each metric's name, unit and field, in index order.
struct MetricEntry {
  const char* name;
  const char* unit;
  double Metrics::*field;
};
const MetricEntry kRegistry[kNumMetrics] = {
    {"settling_time", "s", &Metrics::settling_time},
    {"overshoot", "m", &Metrics::overshoot},
    {"overshoot_axial", "m", &Metrics::overshoot_axial},
    {"overshoot_radial", "m", &Metrics::overshoot_radial},
    {"saturation_duration", "s", &Metrics::saturation_duration},
    {"f2_oscillation_energy", "m^4 s", &Metrics::f2_oscillation_energy},
    {"final_ring_error", "m", &Metrics::final_ring_error},
    {"control_effort", "m^2/s^3", &Metrics::control_effort},
    {"peak_xi", "m/s", &Metrics::peak_xi},
};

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
  totals_ = MetricTotals{};
}

MetricSample ToMetricSample(const Sample& s, const RingParams& ring) {
  double qa[3], e;
  internal::ToArray(s.out.ring.q, qa);
  MetricSample m;
  m.k = s.k;
  m.axial = qa[0];
  lane::RingChannels<double>(qa, ring.radius, &m.radial, &e);
  m.f2 = s.out.ring.f2;
  m.ring_error = s.ring_error;
  m.ud = s.out.ud;
  m.u = s.out.u;
  m.xi = s.x.xi;
  return m;
}

void MetricsAccumulator::Add(const MetricSample& s) {
  const long k = count_;
  const long n = settings_.steps;
  assert(s.k == k && "samples must arrive as k = 0, 1, ..., N");
  if (s.k != k || k > n) stream_ok_ = false;
  double ubar[3], ud[3], u[3], xi[3];
  internal::ToArray(settings_.ubar, ubar);
  internal::ToArray(s.ud, ud);
  internal::ToArray(s.u, u);
  internal::ToArray(s.xi, xi);
  lane::Accumulate<double>(&totals_, k, n, settings_.tol, ubar, s.axial, s.radial, s.f2,
                           s.ring_error, ud, u, xi);
  ++count_;
}

void MetricsAccumulator::operator()(const Sample& s) {
  assert(has_ring_ && "MetricsAccumulator used as an observer needs RingParams");
  if (!has_ring_) stream_ok_ = false;
  Add(ToMetricSample(s, ring_));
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
  const MetricTotals& t = totals_;
  if (!stream_ok_ || !(t.finite == 0.0) || !complete)
    return Penalty(st, Termination::kNonFinite, status.t_end);

  const double dt = st.dt;
  const double T = st.T;
  const double tol = st.tol;
  Metrics m;
  const long last_outside = static_cast<long>(t.last_outside);
  m.settled = t.final_error <= tol;
  m.settling_time = m.settled ? static_cast<double>(last_outside + 1) * dt
                              : T + T * (t.final_error - tol) / tol;
  m.true_settling_time = m.settling_time;
  m.overshoot_axial = t.axial_excursion;
  m.overshoot_radial = t.radial_excursion;
  m.overshoot = std::max(t.axial_excursion, t.radial_excursion);
  m.saturation_duration = dt * static_cast<double>(static_cast<long>(t.saturated));
  m.f2_oscillation_energy = dt * t.f2_sum;
  m.final_ring_error = t.final_error;
  m.control_effort = dt * t.effort_sum;
  m.peak_xi = t.peak_xi;
  m.diverged = false;
  m.termination = Termination::kCompleted;
  m.t_end = status.t_end;
  if (!AllFinite(m)) return Penalty(st, Termination::kNonFinite, status.t_end);
  return m;
}

Metrics MetricsAccumulator::FromTotals(const MetricSettings& settings, const SimStatus& status,
                                       const MetricTotals& totals) {
  MetricsAccumulator acc(settings);
  acc.count_ = status.steps + 1;
  acc.totals_ = totals;
  return acc.Finish(status);
}

Metrics SimulateMetrics(const Plant& plant, const Gains& gains, double settle_tol) {
  MetricsAccumulator acc(MakeMetricSettings(plant, settle_tol), plant.ring);
  const SimStatus status = Simulate(plant, gains, acc);
  return acc.Finish(status);
}

const std::vector<std::string>& MetricNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const MetricEntry& e : kRegistry) n.push_back(e.name);
    return n;
  }();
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
  assert(index >= 0 && index < kNumMetrics && "metric index out of range");
  return index >= 0 && index < kNumMetrics ? m.*kRegistry[index].field : 0.0;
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
  return i < 0 ? nullptr : kRegistry[i].unit;
}

}  // namespace ringtune
