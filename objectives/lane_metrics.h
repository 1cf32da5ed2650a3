// The streaming metrics of spec section 3 (objectives/metrics.h states them), written once over
// a lane type V: MetricsAccumulator::Add() is Accumulate() at width 1, and LaneMetrics, the
// observer of the simulator (core/kernel.h), runs it at every width inside the loop. Comparisons
// are masks, branches selects and counts exact doubles, so every width keeps the same totals.
//
// Internal linkage (see core/lane_math.h): include only from objectives/*.cc.
#pragma once

#include "core/kernel.h"
#include "core/lane_data.h"
#include "core/lane_math.h"
#include "objectives/batch_group.h"
#include "ringtune/objectives/totals.h"

namespace ringtune {
namespace lane {
namespace {

/// The running totals of the metrics in every lane (MetricTotals' fields, per lane).
template <class V>
struct TotalsT {
  using M = MaskOf<V>;
  V finite, last_outside, final_error, axial0, radial0, axial_excursion, radial_excursion;
  V saturated, prev_f2, f2_sum, effort_sum, peak_xi;
  M axial_pos, axial_neg, radial_pos, radial_neg, oscillating;
};

/// The totals' type at a width: at width 1 the plain MetricTotals that MetricsAccumulator holds.
template <class V>
struct TotalsOf {
  using type = TotalsT<V>;
};
template <>
struct TotalsOf<double> {
  using type = MetricTotals;
};

/// The totals before the first sample (MetricTotals' defaults).
template <class V>
void InitTotals(typename TotalsOf<V>::type* t) {
  using T = Traits<V>;
  const V zero = T::Splat(0.0);
  t->finite = zero;
  t->last_outside = T::Splat(-1.0);
  t->final_error = t->axial0 = t->radial0 = t->axial_excursion = t->radial_excursion = zero;
  t->saturated = t->prev_f2 = t->f2_sum = t->effort_sum = t->peak_xi = zero;
  t->oscillating = zero != zero;
  t->axial_pos = t->axial_neg = t->radial_pos = t->radial_neg = t->oscillating;
}

/// Sample k of n (k = 0..n in order) into the totals: the axial channel q_x, the radial channel
/// rho - Rr, f2, the ring error e, the designed and saturated controls and xi.
template <class V>
inline void Accumulate(typename TotalsOf<V>::type* t, long k, long n, V tol, const V* ubar,
                       V axial, V radial, V f2, V e, const V* ud, const V* u, const V* xi) {
  using T = Traits<V>;
  using M = MaskOf<V>;
  const V zero = T::Splat(0.0);
  // Every value finite: x * 0 is +-0 for a finite x and NaN otherwise, and NaN sticks in the sum.
  V fin = axial * 0.0 + radial * 0.0 + f2 * 0.0 + e * 0.0;
  for (int i = 0; i < 3; ++i) fin = fin + (ud[i] * 0.0 + u[i] * 0.0 + xi[i] * 0.0);
  t->finite = t->finite + fin;
  // settling_time: the last sample outside the band (a NaN error counts as outside).
  t->last_outside = Select<V>(e <= tol, t->last_outside, T::Splat(static_cast<double>(k)));
  t->final_error = e;
  // overshoot, per channel, past 0 on the side opposite to where the channel started: -c, c or
  // 0 by the sign of c(t_0).
  if (k == 0) {
    t->axial0 = axial;
    t->radial0 = radial;
    t->axial_pos = t->axial0 > 0.0;
    t->axial_neg = t->axial0 < 0.0;
    t->radial_pos = t->radial0 > 0.0;
    t->radial_neg = t->radial0 < 0.0;
  }
  const V ea = Select<V>(t->axial_pos, -axial, Select<V>(t->axial_neg, axial, zero));
  const V er = Select<V>(t->radial_pos, -radial, Select<V>(t->radial_neg, radial, zero));
  t->axial_excursion = Max<V>(t->axial_excursion, ea);
  t->radial_excursion = Max<V>(t->radial_excursion, er);
  // f2 oscillation: from the first sign change (a comparison of signs) or exact zero on.
  M now = f2 == 0.0;
  if (k > 0) {
    const M crossed =
        T::Or(T::And(t->prev_f2 < 0.0, f2 > 0.0), T::And(t->prev_f2 > 0.0, f2 < 0.0));
    now = T::Or(now, crossed);
  }
  t->oscillating = T::Or(t->oscillating, now);
  t->prev_f2 = f2;
  // The left-rectangle sums over k < n: f2 energy, saturated steps (strictly |ud_i| > ubar_i),
  // control effort.
  if (k < n) {
    t->f2_sum = Select<V>(t->oscillating, t->f2_sum + f2 * f2, t->f2_sum);
    M sat = Abs<V>(ud[0]) > ubar[0];
    sat = T::Or(sat, Abs<V>(ud[1]) > ubar[1]);
    sat = T::Or(sat, Abs<V>(ud[2]) > ubar[2]);
    t->saturated = Select<V>(sat, t->saturated + 1.0, t->saturated);
    t->effort_sum = t->effort_sum + (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  }
  for (int i = 0; i < 3; ++i) t->peak_xi = Max<V>(t->peak_xi, Abs<V>(xi[i]));
}

/// The simulator's observer that accumulates every lane's metrics. tol[j]: lane j's settling
/// band, m.
template <class V>
class LaneMetrics {
 public:
  using T = Traits<V>;

  LaneMetrics(const LaneScenario* const* lanes, const double* tol, int count, long steps)
      : n_(steps) {
    for (int j = 0; j < T::kWidth; ++j) T::Set(&tol_, j, tol[j < count ? j : 0]);
    radius_ = FromLanes<V>(lanes, count, &LaneScenario::radius);
    for (int i = 0; i < 3; ++i) ubar_[i] = FromLanesAt<V>(lanes, count, &LaneScenario::ubar, i);
    InitTotals<V>(&totals_);
  }

  template <class Leader>
  inline void Observe(long k, const SampleLanes<V>& s, const Leader&) {
    V radial, e;
    RingChannels<V>(s.q, radius_, &radial, &e);
    Add(k, s, radial, e);
  }

  /// Sample k into the totals, given its ring channels (RingChannels()).
  inline void Add(long k, const SampleLanes<V>& s, V radial, V e) {
    Accumulate<V>(&totals_, k, n_, tol_, ubar_, s.q[0], radial, s.f2, e, s.ud, s.u, s.x + 6);
  }

  V radius() const { return radius_; }
  const V* ubar() const { return ubar_; }

  /// Lane j's totals.
  void Finish(int j, MetricTotals* r) const {
    r->finite = T::Get(totals_.finite, j);
    r->last_outside = T::Get(totals_.last_outside, j);
    r->final_error = T::Get(totals_.final_error, j);
    r->axial0 = T::Get(totals_.axial0, j);
    r->radial0 = T::Get(totals_.radial0, j);
    r->axial_excursion = T::Get(totals_.axial_excursion, j);
    r->radial_excursion = T::Get(totals_.radial_excursion, j);
    r->saturated = T::Get(totals_.saturated, j);
    r->prev_f2 = T::Get(totals_.prev_f2, j);
    r->f2_sum = T::Get(totals_.f2_sum, j);
    r->effort_sum = T::Get(totals_.effort_sum, j);
    r->peak_xi = T::Get(totals_.peak_xi, j);
    r->axial_pos = T::GetMask(totals_.axial_pos, j);
    r->axial_neg = T::GetMask(totals_.axial_neg, j);
    r->radial_pos = T::GetMask(totals_.radial_pos, j);
    r->radial_neg = T::GetMask(totals_.radial_neg, j);
    r->oscillating = T::GetMask(totals_.oscillating, j);
  }

 private:
  long n_;
  V tol_, radius_, ubar_[3];
  typename TotalsOf<V>::type totals_;
};

/// The simulator with the lane metrics: lane j < count's status and totals. `forcing`: the
/// group's table (BuildForcing()) or nullptr.
template <class V>
void SimulateMetricsGroup(const GroupShared& s, const LaneScenario* const* lanes,
                          const double* tol, int count, LaneCheckFn check, const double* forcing,
                          LaneStatus* status, MetricTotals* totals) {
  LaneMetrics<V> obs(lanes, tol, count, s.steps);
  SimulateLanes<V>(s, lanes, count, check, forcing, obs, status);
  for (int j = 0; j < count; ++j) obs.Finish(j, &totals[j]);
}

/// LaneMetrics, plus what ResidualAccumulator needs of each lane's samples (its operator()):
/// the ring error at every tracking sample (into r->errors[j]), the sum of the squared relative
/// excesses of the designed control over k < r->saturation_steps, and whether every ring error
/// was finite. The same comparisons and the same order of operations, so the same bits. A lane
/// that stops keeps being observed (reset to its initial state); its residuals are the
/// penalties whatever was recorded, as for ResidualAccumulator.
template <class V>
class LaneMetricsResiduals : public LaneMetrics<V> {
 public:
  using T = Traits<V>;

  LaneMetricsResiduals(const LaneScenario* const* lanes, const double* tol, int count, long steps,
                       internal::LaneResiduals* r)
      : LaneMetrics<V>(lanes, tol, count, steps), r_(r), count_(count) {
    sat_ = fin_ = T::Splat(0.0);
  }

  template <class Leader>
  inline void Observe(long k, const SampleLanes<V>& s, const Leader&) {
    V radial, e;
    RingChannels<V>(s.q, this->radius(), &radial, &e);
    this->Add(k, s, radial, e);
    if (k % r_->stride == 0) {
      const long j = k / r_->stride;
      if (j < r_->samples) {
        for (int l = 0; l < count_; ++l) r_->errors[l][j] = T::Get(e, l);
      }
    }
    if (k < r_->saturation_steps) {
      const V zero = T::Splat(0.0);
      const V* ubar = this->ubar();
      for (int i = 0; i < 3; ++i) {
        const V excess = Max<V>(zero, Abs<V>(s.ud[i]) / ubar[i] - 1.0);
        sat_ = sat_ + excess * excess;
      }
    }
    fin_ = fin_ + e * 0.0;  // NaN, and stays NaN, once a ring error is not finite
  }

  /// Lane j's totals and residual sums.
  void Finish(int j, MetricTotals* t) const {
    LaneMetrics<V>::Finish(j, t);
    r_->saturation_sum[j] = T::Get(sat_, j);
    r_->finite[j] = T::Get(fin_, j) == 0.0;
  }

 private:
  internal::LaneResiduals* r_;
  int count_;
  V sat_, fin_;
};

/// SimulateMetricsGroup() with the residuals' samples and sums (LaneMetricsResiduals) in *r.
template <class V>
void SimulateResidualsGroup(const GroupShared& s, const LaneScenario* const* lanes,
                            const double* tol, int count, LaneCheckFn check,
                            const double* forcing, LaneStatus* status, MetricTotals* totals,
                            internal::LaneResiduals* r) {
  LaneMetricsResiduals<V> obs(lanes, tol, count, s.steps, r);
  SimulateLanes<V>(s, lanes, count, check, forcing, obs, status);
  for (int j = 0; j < count; ++j) obs.Finish(j, &totals[j]);
}

}  // namespace
}  // namespace lane
}  // namespace ringtune
