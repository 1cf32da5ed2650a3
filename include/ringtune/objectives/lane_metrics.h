// MetricsAccumulator::Add() (objectives/metrics.cc) for W lanes at once: the observer of the
// batched simulator (core/batch_kernel.h), inlined into its loop. Each lane keeps the running
// totals of its own scenario in vector form, with the same operations in the same order as the
// scalar accumulator (comparisons become masks, branches selects, counts exact doubles), so the
// totals handed to MetricsAccumulator::FinishLane() are the scalar ones, bit for bit.
//
// Internal linkage (see core/lane_math.h): include only from objectives/batch_group_*.cc.
#pragma once

#include "ringtune/core/batch_kernel.h"
#include "ringtune/core/batch_sim.h"
#include "ringtune/core/lane_math.h"

namespace ringtune {
namespace lane {
namespace {

template <class V>
class LaneMetrics {
 public:
  using T = Traits<V>;
  using M = MaskOf<V>;

  LaneMetrics(const LaneScenario* const* lanes, int count, long steps) : n_(steps) {
    tol_ = FromLanes<V>(lanes, count, &LaneScenario::tol);
    radius_ = FromLanes<V>(lanes, count, &LaneScenario::radius);
    for (int i = 0; i < 3; ++i) ubar_[i] = FromLanesAt<V>(lanes, count, &LaneScenario::ubar, i);
    const V zero = T::Splat(0.0);
    finite_ = zero;
    last_outside_ = T::Splat(-1.0);
    final_error_ = axial0_ = radial0_ = axial_exc_ = radial_exc_ = zero;
    saturated_ = prev_f2_ = f2_sum_ = effort_ = peak_xi_ = zero;
    oscillating_ = zero != zero;
    axial_pos_ = axial_neg_ = radial_pos_ = radial_neg_ = oscillating_;
  }

  inline void Observe(long k, const SampleLanes<V>& s) {
    const V zero = T::Splat(0.0);
    const V rho = T::Sqrt(s.q[1] * s.q[1] + s.q[2] * s.q[2]);
    const V radial = rho - radius_;
    const V axial = s.q[0];
    const V e = T::Sqrt(s.q[0] * s.q[0] + radial * radial);  // RingError()
    // AllFinite(): x * 0 is +-0 for a finite x and NaN otherwise, and NaN sticks in the sum.
    V fin = axial * 0.0 + radial * 0.0 + s.f2 * 0.0 + e * 0.0;
    for (int i = 0; i < 3; ++i) fin = fin + (s.ud[i] * 0.0 + s.u[i] * 0.0 + s.xi[i] * 0.0);
    finite_ = finite_ + fin;
    const V kd = T::Splat(static_cast<double>(k));
    last_outside_ = Select<V>(e <= tol_, last_outside_, kd);
    final_error_ = e;
    if (k == 0) {
      axial0_ = axial;
      radial0_ = radial;
      axial_pos_ = axial0_ > 0.0;
      axial_neg_ = axial0_ < 0.0;
      radial_pos_ = radial0_ > 0.0;
      radial_neg_ = radial0_ < 0.0;
    }
    // Excursion(c0, c): -c, c or 0 by the sign of c0.
    const V ea = Select<V>(axial_pos_, -axial, Select<V>(axial_neg_, axial, zero));
    const V er = Select<V>(radial_pos_, -radial, Select<V>(radial_neg_, radial, zero));
    axial_exc_ = Max<V>(axial_exc_, ea);
    radial_exc_ = Max<V>(radial_exc_, er);
    // f2 oscillation.
    const M is_zero = s.f2 == 0.0;
    M now = is_zero;
    if (k > 0) {
      const M crossed = T::Or(T::And(prev_f2_ < 0.0, s.f2 > 0.0), T::And(prev_f2_ > 0.0, s.f2 < 0.0));
      now = T::Or(now, crossed);
    }
    oscillating_ = T::Or(oscillating_, now);
    prev_f2_ = s.f2;
    if (k < n_) {
      f2_sum_ = Select<V>(oscillating_, f2_sum_ + s.f2 * s.f2, f2_sum_);
      M sat = Abs<V>(s.ud[0]) > ubar_[0];
      sat = T::Or(sat, Abs<V>(s.ud[1]) > ubar_[1]);
      sat = T::Or(sat, Abs<V>(s.ud[2]) > ubar_[2]);
      saturated_ = Select<V>(sat, saturated_ + 1.0, saturated_);
      effort_ = effort_ + (s.u[0] * s.u[0] + s.u[1] * s.u[1] + s.u[2] * s.u[2]);
    }
    for (int i = 0; i < 3; ++i) peak_xi_ = Max<V>(peak_xi_, Abs<V>(s.xi[i]));
  }

  /// Lane j's totals into r (its SimStatus fields must already be set).
  void Finish(int j, LaneResult* r) const {
    r->count = r->steps + 1;
    r->all_finite = T::Get(finite_, j) == 0.0;
    r->last_outside = static_cast<long>(T::Get(last_outside_, j));
    r->final_error = T::Get(final_error_, j);
    r->axial0 = T::Get(axial0_, j);
    r->radial0 = T::Get(radial0_, j);
    r->axial_excursion = T::Get(axial_exc_, j);
    r->radial_excursion = T::Get(radial_exc_, j);
    r->saturated = static_cast<long>(T::Get(saturated_, j));
    r->prev_f2 = T::Get(prev_f2_, j);
    r->oscillating = T::GetMask(oscillating_, j);
    r->f2_sum = T::Get(f2_sum_, j);
    r->effort_sum = T::Get(effort_, j);
    r->peak_xi = T::Get(peak_xi_, j);
  }

 private:
  long n_;
  V tol_, radius_, ubar_[3];
  V finite_, last_outside_, final_error_, axial0_, radial0_, axial_exc_, radial_exc_;
  V saturated_, prev_f2_, f2_sum_, effort_, peak_xi_;
  M axial_pos_, axial_neg_, radial_pos_, radial_neg_, oscillating_;
};

/// The batched simulator with the lane metrics: lane j < count's SimStatus and totals. `forcing`:
/// the group's table (BuildForcing()) or nullptr.
template <class V>
void SimulateMetricsGroup(const GroupShared& s, const LaneScenario* const* lanes, int count,
                          LaneCheckFn check, const double* forcing, LaneResult* result) {
  LaneMetrics<V> obs(lanes, count, s.steps);
  SimulateLanes<V>(s, lanes, count, check, forcing, obs, result);
  for (int j = 0; j < count; ++j) obs.Finish(j, &result[j]);
}

}  // namespace
}  // namespace lane
}  // namespace ringtune
