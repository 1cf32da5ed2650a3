// The simulator: fixed-step RK4 of the closed loop for W scenarios at once, one per SIMD lane,
// written once as a template over the lane type V (double, or a vector of doubles from
// core/lanes_x86.h). Simulate() is its width-1 instantiation; the batched metrics run it at
// widths 1, 4 and 8. The equations are in core/kernel_model.h and core/kernel_exogenous.h.
//
// Per lane and per step there is no branch: the leader kind, the feed-forward and the gusts are
// blends under per-lane masks, the cap and the filter limits are selects. Group-wide choices
// (the frame, the switching law, the filter limits) are template parameters, fixed at setup. A
// lane that diverges is found by one vector test per step; only when it fails does generic code
// decide (exactly CheckState()), and a stopped lane is reset to its initial state so that it
// keeps computing ordinary numbers while the group runs on; the group stops when every lane has
// stopped.
//
// The leader and the wind do not depend on the gains. So a Batch tabulates them once per group
// (BuildForcing(): the same EvalLeader()/EvalWind() calls at the same stage times), and later
// runs read them (TabulatedForcing) instead of recomputing them: the same values, so the same
// bits, without the trigonometry and the Bessel series in the loop. Only in the inertial frame
// (the leader frame needs the whole rotation).
//
// Internal linkage throughout (see lane_math.h).
#pragma once

#include <cstring>

#include "core/kernel_exogenous.h"
#include "core/kernel_model.h"
#include "core/lane_data.h"
#include "core/lane_math.h"

namespace ringtune {
namespace lane {
namespace {

/// Doubles per lane and stage time in a group's forcing table: the leader and the wind (15), or
/// for a group of straight leaders the wind only (3, or 0 without gusts: nothing to tabulate).
constexpr int kForcingFull = 15;
constexpr int kForcingWind = 3;

template <class V>
struct StateLanes {
  V x[15];  // p, v, xi, x1, x2
};

/// Doubles per lane and stage time of a group's forcing table: kForcingFull, kForcingWind, or
/// 0 where nothing is tabulated (the leader frame, or straight leaders in calm air).
template <class V>
int ForcingFields(const GroupShared& s, const LaneConst<V>& c) {
  if (s.leader_frame) return 0;
  if (c.all_straight) return c.any_gust ? kForcingWind : 0;
  return kForcingFull;
}

/// A group's forcing table: stage 2k at t = k dt, stage 2k + 1 at k dt + dt/2, k = 0..steps
/// (the stage times of the loop below, computed as it computes them); stage `st`, field f, lane
/// j at out[(st * fields + f) * W + j]. The fields: p, v, a_x, a_y, R c, wz, wind (kForcingFull),
/// or the wind (kForcingWind).
template <class V>
void BuildForcingT(const GroupShared& s, const LaneConst<V>& c, int fields, double* out) {
  using T = Traits<V>;
  constexpr int W = T::kWidth;
  const double dt = s.dt;
  const double half = 0.5 * dt;
  const long n = s.steps;
  auto put = [&](long stage, V t) {
    double* r = out + static_cast<size_t>(stage) * static_cast<size_t>(fields * W);
    V vals[kForcingFull];
    int m = 0;
    if (fields == kForcingFull) {
      LeaderLanes<V> L;
      EvalLeader<V>(c, t, &L);
      for (int i = 0; i < 3; ++i) vals[m++] = L.p[i];
      for (int i = 0; i < 3; ++i) vals[m++] = L.v[i];
      vals[m++] = L.a[0];
      vals[m++] = L.a[1];
      for (int i = 0; i < 3; ++i) {
        vals[m++] = c.all_straight ? c.Rc0[i] : RotatedCentre<V>(L.R, c.center, i);
      }
      vals[m++] = L.wz;
    }
    V w[3];
    EvalWind<V>(c, t, w);
    for (int i = 0; i < 3; ++i) vals[m++] = w[i];
    for (int f = 0; f < fields; ++f) std::memcpy(r + f * W, &vals[f], sizeof(V));
  };
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt;
    put(2 * k, T::Splat(t));
    if (k < n) put(2 * k + 1, T::Splat(t + half));
  }
}

/// The leader and the wind at the stage times of one step: now (t_k), half (t_k + dt/2) and next
/// (t_{k+1}), which becomes now at Advance() (the buffers swap roles instead of being copied).
template <class L>
class StageForcing {
 public:
  const L& now() const { return f_[cur_]; }
  const L& half() const { return fh_; }
  const L& next() const { return f_[1 - cur_]; }
  void Advance() { cur_ = 1 - cur_; }

 protected:
  L f_[2], fh_;
  int cur_ = 0;
};

/// The loop's leader and wind, computed at each stage time (any frame).
template <class V>
class ComputedForcing : public StageForcing<LeaderLanes<V>> {
 public:
  explicit ComputedForcing(const LaneConst<V>& c) : c_(c) {
    Eval(Traits<V>::Splat(0.0), &this->f_[0]);
  }
  /// The half step and the next step of step k (t = k dt).
  __attribute__((always_inline)) void Step(long k, double t, double half, double dt) {
    Eval(Traits<V>::Splat(t + half), &this->fh_);
    Eval(Traits<V>::Splat(static_cast<double>(k + 1) * dt), &this->f_[1 - this->cur_]);
  }

 private:
  __attribute__((always_inline)) void Eval(V t, LeaderLanes<V>* L) const {
    EvalLeader<V>(c_, t, L);
    EvalWind<V>(c_, t, L->w);
  }
  const LaneConst<V>& c_;
};

/// The loop's leader and wind read from the group's forcing table (BuildForcingT): the same
/// values. kFull: the whole leader is tabulated; else the leaders are straight (computed here
/// as EvalLeader() does) and only the wind is tabulated.
template <class V, bool kFull>
class TabulatedForcing : public StageForcing<ForcingLanes<V>> {
 public:
  using Leader = ForcingLanes<V>;
  TabulatedForcing(const LaneConst<V>& c, const double* table) : c_(c), table_(table) {
    Load(0, Traits<V>::Splat(0.0), &this->f_[0]);
  }
  __attribute__((always_inline)) void Step(long k, double t, double half, double dt) {
    Load(2 * k + 1, Traits<V>::Splat(t + half), &this->fh_);
    Load(2 * k + 2, Traits<V>::Splat(static_cast<double>(k + 1) * dt), &this->f_[1 - this->cur_]);
  }

 private:
  static constexpr int kW = Traits<V>::kWidth;
  static constexpr int kFields = kFull ? kForcingFull : kForcingWind;
  __attribute__((always_inline)) void Load(long stage, V t, Leader* F) const {
    const double* r = table_ + static_cast<size_t>(stage) * static_cast<size_t>(kFields * kW);
    auto ld = [r](int f) {
      V v;
      std::memcpy(&v, r + f * kW, sizeof v);
      return v;
    };
    const V zero = Traits<V>::Splat(0.0);
    if constexpr (kFull) {
      for (int i = 0; i < 3; ++i) {
        F->p[i] = ld(i);
        F->v[i] = ld(3 + i);
        F->rc[i] = ld(8 + i);
        F->w[i] = ld(12 + i);
      }
      F->a[0] = ld(6);
      F->a[1] = ld(7);
      F->a[2] = zero;  // EvalLeader(): no kind writes a_z
      F->wz = ld(11);
    } else {
      for (int i = 0; i < 3; ++i) {
        F->p[i] = c_.pos[i] + c_.v0[i] * t;  // EvalLeader()'s straight leader
        F->v[i] = c_.v0[i];
        F->a[i] = zero;
        F->rc[i] = c_.Rc0[i];
        F->w[i] = ld(i);
      }
      F->wz = zero;
    }
  }
  const LaneConst<V>& c_;
  const double* table_;
};

/// The fixed-step RK4 simulation of up to W lanes (count <= W; unused lanes repeat lane 0 and are
/// ignored), with obs.Observe(k, SampleLanes, leader) called at every step boundary t_k = k dt,
/// k = 0..N. result[j] receives lane j's SimStatus. Simulate() (core/simulate.h) is this loop at
/// width 1.
template <class V, bool kGeneral, class Forcing, class Observer>
void SimulateLanesT(const GroupShared& s, const LaneConst<V>& c, const LaneScenario* const* lanes,
                    int count, LaneCheckFn check, Forcing& forcing, Observer& obs,
                    LaneStatus* result) {
  using T = Traits<V>;
  constexpr int W = T::kWidth;
  const double dt = s.dt;
  const double half = 0.5 * dt;
  const long n = s.steps;
  StateLanes<V> x0, x;
  for (int i = 0; i < 15; ++i) x0.x[i] = FromLanesAt<V>(lanes, count, &LaneScenario::x0, i);
  x = x0;
  bool active[W];
  int n_active = 0;
  for (int j = 0; j < W; ++j) {
    const LaneScenario& l = *lanes[j < count ? j : 0];
    active[j] = j < count && l.initial_termination == 0;
    result[j].termination = j < count ? l.initial_termination : 0;
    result[j].steps = -1;
    result[j].t_end = 0.0;
    n_active += active[j] ? 1 : 0;
  }
  if (n_active == 0) return;
  V k1[15], k2[15], k3[15], k4[15], y[15];
  SampleLanes<V> sample;
  const double h6 = dt / 6.0;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    LaneDerivatives<V, kGeneral, true>(s, c, forcing.now(), x.x, k1, &sample);
    obs.Observe(k, sample, forcing.now());
    if (k == n) break;
    forcing.Step(k, t, half, dt);
    const auto& lh = forcing.half();
    const auto& l1 = forcing.next();
    for (int i = 0; i < 15; ++i) y[i] = x.x[i] + half * k1[i];
    LaneDerivatives<V, kGeneral, false>(s, c, lh, y, k2, nullptr);
    for (int i = 0; i < 15; ++i) y[i] = x.x[i] + half * k2[i];
    LaneDerivatives<V, kGeneral, false>(s, c, lh, y, k3, nullptr);
    for (int i = 0; i < 15; ++i) y[i] = x.x[i] + dt * k3[i];
    LaneDerivatives<V, kGeneral, false>(s, c, l1, y, k4, nullptr);
    for (int i = 0; i < 15; ++i) x.x[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);

    // StateBoundsFastCheck, in every lane at once; CheckState() decides where it fails.
    const V dx0 = x.x[0] - l1.p[0], dx1 = x.x[1] - l1.p[1], dx2 = x.x[2] - l1.p[2];
    const V dv0 = x.x[3] - l1.v[0], dv1 = x.x[4] - l1.v[1], dv2 = x.x[5] - l1.v[2];
    const V d2 = dx0 * dx0 + dx1 * dx1 + dx2 * dx2;
    const V s2 = dv0 * dv0 + dv1 * dv1 + dv2 * dv2;
    MaskOf<V> ok = T::And(d2 <= s.fast_distance2, s2 <= s.fast_speed2);
    for (int i = 6; i < 15; ++i) ok = T::And(ok, Abs(x.x[i]) <= s.max_internal);
    if (!s.fast_usable || !T::All(ok)) {
      for (int j = 0; j < W; ++j) {
        if (s.fast_usable && T::GetMask(ok, j)) continue;
        if (!active[j]) {  // a stopped or unused lane: back to ordinary numbers
          for (int i = 0; i < 15; ++i) T::Set(&x.x[i], j, T::Get(x0.x[i], j));
          continue;
        }
        double xs[15], lp[3], lv[3];
        for (int i = 0; i < 15; ++i) xs[i] = T::Get(x.x[i], j);
        for (int i = 0; i < 3; ++i) lp[i] = T::Get(l1.p[i], j), lv[i] = T::Get(l1.v[i], j);
        const int term = check(s, xs, lp, lv);
        if (term == 0) continue;
        active[j] = false;
        --n_active;
        result[j].termination = term;
        result[j].steps = k;
        result[j].t_end = t;
        for (int i = 0; i < 15; ++i) T::Set(&x.x[i], j, T::Get(x0.x[i], j));
      }
      if (n_active == 0) return;
    }
    forcing.Advance();
  }
  for (int j = 0; j < W; ++j) {
    if (!active[j]) continue;
    result[j].termination = 0;
    result[j].steps = n;
    result[j].t_end = static_cast<double>(n) * dt;
  }
}

/// SimulateLanesT() with the group's choice of the general or the paper's loop.
template <class V, class Forcing, class Observer>
void SimulateWith(const GroupShared& s, const LaneConst<V>& c, const LaneScenario* const* lanes,
                  int count, LaneCheckFn check, Forcing& f, Observer& obs, LaneStatus* result) {
  if (s.leader_frame || s.sign_switching || s.limits) {
    SimulateLanesT<V, true>(s, c, lanes, count, check, f, obs, result);
  } else {
    SimulateLanesT<V, false>(s, c, lanes, count, check, f, obs, result);
  }
}

/// `forcing`: the group's table from BuildForcing() (same lanes, same shared part), or nullptr
/// to compute the leader and the wind in the loop. The same bits either way.
template <class V, class Observer>
void SimulateLanes(const GroupShared& s, const LaneScenario* const* lanes, int count,
                   LaneCheckFn check, const double* forcing, Observer& obs, LaneStatus* result) {
  LaneConst<V> c{};  // value-initialised: else GCC 12 warns -Wmaybe-uninitialized (falsely)
  BuildConst<V>(lanes, count, &c);
  const int fields = forcing != nullptr ? ForcingFields<V>(s, c) : 0;
  if (fields == kForcingFull) {
    TabulatedForcing<V, true> f(c, forcing);
    SimulateWith<V>(s, c, lanes, count, check, f, obs, result);
  } else if (fields == kForcingWind) {
    TabulatedForcing<V, false> f(c, forcing);
    SimulateWith<V>(s, c, lanes, count, check, f, obs, result);
  } else {
    ComputedForcing<V> f(c);
    SimulateWith<V>(s, c, lanes, count, check, f, obs, result);
  }
}

/// SimulateLanes() with the leader and the wind computed in the loop (no forcing table): the
/// observer then sees the whole leader (LeaderLanes) at each sample.
template <class V, class Observer>
void SimulateLanesComputed(const GroupShared& s, const LaneScenario* const* lanes, int count,
                           LaneCheckFn check, Observer& obs, LaneStatus* result) {
  LaneConst<V> c{};
  BuildConst<V>(lanes, count, &c);
  ComputedForcing<V> f(c);
  SimulateWith<V>(s, c, lanes, count, check, f, obs, result);
}

/// The size (doubles) of the group's forcing table, 0 if nothing is tabulated for it; with `out`
/// (room for that many), the table is filled too.
template <class V>
size_t BuildForcing(const GroupShared& s, const LaneScenario* const* lanes, int count,
                    double* out) {
  LaneConst<V> c{};
  BuildConst<V>(lanes, count, &c);
  const int fields = ForcingFields<V>(s, c);
  if (fields > 0 && out != nullptr) BuildForcingT<V>(s, c, fields, out);
  return static_cast<size_t>(fields) * Traits<V>::kWidth * static_cast<size_t>(2 * s.steps + 1);
}

}  // namespace
}  // namespace lane
}  // namespace ringtune
