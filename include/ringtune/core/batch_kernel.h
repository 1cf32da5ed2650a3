// The batched simulator: W scenarios advanced at once, one per SIMD lane, written once as a
// template over the lane type V (double, or a vector of doubles from core/lanes_x86.h).
//
// Every lane computes exactly the operations of Simulate() (core/simulate.h) with Derivatives()
// (core/model.h) and LeaderModel::Eval() (core/leader.cc), in the same order: elementwise IEEE
// operations, the fixed-order products of ring.h, the lane math of lane_math.h, and selects in
// place of branches. So a lane's trajectory is bit-identical to the scalar simulator's, at any
// width and whatever the other lanes hold (tests/eval_batch_width_test.cc compares bits).
//
// Per lane and per step there is no branch: the leader kind, the feed-forward and the gusts are
// blends under per-lane masks (a kind no lane of the group has is not computed), the cap and
// the filter limits are selects. Group-wide choices (the frame, the switching law, the filter
// limits) are template parameters, fixed at setup. A lane that diverges is found by one vector
// test per step; only when it fails does generic code decide (exactly CheckState()), and a
// stopped lane is reset to its initial state so that it keeps computing ordinary numbers while
// the group runs on; the group stops when every lane has stopped.
//
// The leader and the wind do not depend on the gains. So a Batch tabulates them once per group,
// at its second run (BuildForcing(), the same EvalLeader()/EvalWind() calls at the same stage
// times), and later runs read them (ForcingLanes) instead of recomputing them: the same values, so the
// same bits, without the trigonometry and the Bessel series in the loop. Only in the inertial
// frame (the leader frame needs the whole rotation).
//
// Internal linkage throughout (see lane_math.h): include only from the per-target translation
// units (objectives/batch_group_*.cc).
#pragma once

#include "ringtune/core/batch_sim.h"
#include "ringtune/core/lane_math.h"

#include <cstring>
#include <type_traits>

namespace ringtune {
namespace lane {
namespace {

/// The group's constants, broadcast into lanes.
template <class V>
struct LaneConst {
  using M = MaskOf<V>;
  M is_straight, is_turn, is_sturn, feedforward;
  bool any_turn = false, any_sturn = false, all_straight = true, any_ff = false, any_gust = false;
  // Every lane of the group is of the kind: its blends are the kind's own values (no select).
  bool all_turn = true, all_sturn = true;
  V pos[3], speed, chi0, cg0, sg0, cc0, sc0, R0[9], v0[3], turn_rate, vh, amplitude, sturn_w,
      sturn_aw, bessel0;
  int max_terms = 0;
  V series[kLaneMaxTerms];
  M term_on[kLaneMaxTerms];
  // Every S-turn lane of the group has term n: the term's blend is the plain sum there (and the
  // other lanes' values are discarded by the kind's blend).
  bool term_all[kLaneMaxTerms];
  V center[3], radius, rr, ubar[3];
  V w_const[3], gust_amp[3], gust_w[3], gust_phase[3];
  M gust[3];
  bool all_gust[3];  // every lane has the gust on the axis (no select)
  V Rc0[3];  // R0 * c, for an all-straight group in the inertial frame
  V tol;
};

/// Row i of R c, the ring centre rotated into the world frame: EvalRing()'s product, in its
/// order (R row-major, 9 entries).
template <class V>
inline V RotatedCentre(const V* R, const V* center, int i) {
  return R[3 * i] * center[0] + R[3 * i + 1] * center[1] + R[3 * i + 2] * center[2];
}

template <class V>
struct LeaderLanes {
  V p[3], v[3], a[3], R[9], wz;
};

/// The exogenous inputs at one stage time, as LaneDerivatives() reads them in the inertial
/// frame: the leader's p, v, a (a_z is +0 for every kind), wz, R c (the ring centre rotated as
/// EvalRing() does it) and the wind. From a forcing table, or computed for a straight group.
template <class V>
struct ForcingLanes {
  V p[3], v[3], a[3], rc[3], wz, w[3];
};

/// Doubles per lane and stage time in a group's forcing table: the leader and the wind (15), or
/// for a group of straight leaders the wind only (3, or 0 without gusts: nothing to tabulate).
constexpr int kForcingFull = 15;
constexpr int kForcingWind = 3;

template <class V>
struct StateLanes {
  V x[15];  // p, v, xi, x1, x2
};

/// What the observer sees at a step boundary.
template <class V>
struct SampleLanes {
  V q[3], f2, ud[3], u[3];
  const V* xi;
};

template <class V>
V FromLanes(const LaneScenario* const* lanes, int count, double LaneScenario::*field) {
  V v = Traits<V>::Splat(0.0);
  for (int j = 0; j < Traits<V>::kWidth; ++j) Traits<V>::Set(&v, j, lanes[j < count ? j : 0]->*field);
  return v;
}

template <class V, size_t N>
V FromLanesAt(const LaneScenario* const* lanes, int count, double (LaneScenario::*field)[N],
              int i) {
  V v = Traits<V>::Splat(0.0);
  for (int j = 0; j < Traits<V>::kWidth; ++j)
    Traits<V>::Set(&v, j, (lanes[j < count ? j : 0]->*field)[i]);
  return v;
}

/// A mask from a per-lane predicate (setup only).
template <class V, class P>
MaskOf<V> MaskFrom(const LaneScenario* const* lanes, int count, P pred) {
  V v = Traits<V>::Splat(0.0);
  for (int j = 0; j < Traits<V>::kWidth; ++j)
    Traits<V>::Set(&v, j, pred(*lanes[j < count ? j : 0]) ? 1.0 : 0.0);
  return v != 0.0;
}

template <class V>
void BuildConst(const LaneScenario* const* lanes, int count, LaneConst<V>* c) {
  constexpr int W = Traits<V>::kWidth;
  c->is_straight = MaskFrom<V>(lanes, count, [](const LaneScenario& l) { return l.kind == 0; });
  c->is_sturn = MaskFrom<V>(lanes, count, [](const LaneScenario& l) { return l.kind == 1; });
  c->is_turn = MaskFrom<V>(lanes, count, [](const LaneScenario& l) { return l.kind == 2; });
  c->feedforward = MaskFrom<V>(lanes, count, [](const LaneScenario& l) { return l.feedforward; });
  for (int j = 0; j < W; ++j) {
    const LaneScenario& l = *lanes[j < count ? j : 0];
    c->any_turn = c->any_turn || l.kind == 2;
    c->any_sturn = c->any_sturn || l.kind == 1;
    c->all_straight = c->all_straight && l.kind == 0;
    c->all_turn = c->all_turn && l.kind == 2;
    c->all_sturn = c->all_sturn && l.kind == 1;
    c->any_ff = c->any_ff || l.feedforward;
    c->any_gust = c->any_gust || l.gust[0] || l.gust[1] || l.gust[2];
    if (l.kind == 1 && l.terms > c->max_terms) c->max_terms = l.terms;
  }
  for (int i = 0; i < 3; ++i) {
    c->pos[i] = FromLanesAt<V>(lanes, count, &LaneScenario::pos, i);
    c->v0[i] = FromLanesAt<V>(lanes, count, &LaneScenario::v0, i);
    c->center[i] = FromLanesAt<V>(lanes, count, &LaneScenario::center, i);
    c->ubar[i] = FromLanesAt<V>(lanes, count, &LaneScenario::ubar, i);
    c->w_const[i] = FromLanesAt<V>(lanes, count, &LaneScenario::w_const, i);
    c->gust_amp[i] = FromLanesAt<V>(lanes, count, &LaneScenario::gust_amp, i);
    // 2.0 * M_PI * f: as Disturbance::Eval() groups it, (2 pi) f.
    c->gust_w[i] = (2.0 * M_PI) * FromLanesAt<V>(lanes, count, &LaneScenario::gust_freq, i);
    c->gust_phase[i] = FromLanesAt<V>(lanes, count, &LaneScenario::gust_phase, i);
    const int axis = i;
    c->gust[i] =
        MaskFrom<V>(lanes, count, [axis](const LaneScenario& l) { return l.gust[axis]; });
    c->all_gust[i] = true;
    for (int j = 0; j < W; ++j) c->all_gust[i] = c->all_gust[i] && lanes[j < count ? j : 0]->gust[axis];
  }
  for (int i = 0; i < 9; ++i) c->R0[i] = FromLanesAt<V>(lanes, count, &LaneScenario::R0, i);
  c->speed = FromLanes<V>(lanes, count, &LaneScenario::speed);
  c->chi0 = FromLanes<V>(lanes, count, &LaneScenario::chi0);
  c->cg0 = FromLanes<V>(lanes, count, &LaneScenario::cg0);
  c->sg0 = FromLanes<V>(lanes, count, &LaneScenario::sg0);
  c->cc0 = FromLanes<V>(lanes, count, &LaneScenario::cc0);
  c->sc0 = FromLanes<V>(lanes, count, &LaneScenario::sc0);
  c->turn_rate = FromLanes<V>(lanes, count, &LaneScenario::turn_rate);
  c->vh = c->speed * c->cg0;
  c->amplitude = FromLanes<V>(lanes, count, &LaneScenario::amplitude);
  c->sturn_w = FromLanes<V>(lanes, count, &LaneScenario::sturn_w);
  c->sturn_aw = c->amplitude * c->sturn_w;
  c->bessel0 = FromLanes<V>(lanes, count, &LaneScenario::bessel0);
  for (int n = 0; n < c->max_terms; ++n) {
    c->series[n] = FromLanesAt<V>(lanes, count, &LaneScenario::series, n);
    const int nn = n;
    c->term_on[n] =
        MaskFrom<V>(lanes, count, [nn](const LaneScenario& l) { return l.kind == 1 && nn < l.terms; });
    c->term_all[n] = true;
    for (int j = 0; j < W; ++j) {
      const LaneScenario& l = *lanes[j < count ? j : 0];
      if (l.kind == 1 && !(nn < l.terms)) c->term_all[n] = false;
    }
  }
  c->radius = FromLanes<V>(lanes, count, &LaneScenario::radius);
  c->rr = c->radius * c->radius;
  for (int i = 0; i < 3; ++i) {
    c->Rc0[i] = RotatedCentre<V>(c->R0, c->center, i);
  }
  c->tol = FromLanes<V>(lanes, count, &LaneScenario::tol);
}

/// LeaderModel::Eval(t) in every lane, each by its own kind.
template <class V>
__attribute__((always_inline)) inline void EvalLeader(const LaneConst<V>& c, V t, LeaderLanes<V>* L) {
  const V zero = Traits<V>::Splat(0.0);
  // Straight.
  for (int i = 0; i < 9; ++i) L->R[i] = c.R0[i];
  for (int i = 0; i < 3; ++i) {
    L->v[i] = c.v0[i];
    L->p[i] = c.pos[i] + c.v0[i] * t;
    L->a[i] = zero;
  }
  L->wz = zero;
  if (c.all_straight) return;
  // The course angle of the rotating kinds.
  V s1 = zero, c1 = zero;
  V chi = c.chi0 + c.turn_rate * t;  // turn
  if (c.any_sturn) {
    const V th = c.sturn_w * t;
    SinCos<V>(th, &s1, &c1);
    const V chi_s = c.chi0 + c.amplitude * s1;
    chi = c.all_sturn ? chi_s : Select<V>(c.is_sturn, chi_s, chi);
  }
  V sc, cc;
  SinCos<V>(chi, &sc, &cc);
  if (c.any_turn) {
    const MaskOf<V> m = c.is_turn;
    const bool only = c.all_turn;  // m all true: each blend is its first operand
    auto blend = [only, m](V a, V b) { return only ? a : Select<V>(m, a, b); };
    const V w = c.turn_rate;
    const V R[9] = {cc * c.cg0, -sc, cc * c.sg0, sc * c.cg0, cc, sc * c.sg0, -c.sg0, zero, c.cg0};
    for (int i = 0; i < 9; ++i) L->R[i] = blend(R[i], L->R[i]);
    const V v[3] = {c.speed * R[0], c.speed * R[3], c.speed * R[6]};
    const V vh = c.vh;
    const V aw = Abs<V>(w) * Select<V>(t > 1.0, t, Traits<V>::Splat(1.0));
    const MaskOf<V> degenerate = aw < 1e-9;
    const V mid = c.chi0 + 0.5 * w * t;
    const V chord = 2.0 * Sin<V>(0.5 * w * t) / w;
    V sm, cm;
    SinCos<V>(mid, &sm, &cm);
    const V px = Select<V>(degenerate, c.pos[0] + v[0] * t, c.pos[0] + vh * cm * chord);
    const V py = Select<V>(degenerate, c.pos[1] + v[1] * t, c.pos[1] + vh * sm * chord);
    const V pz = c.pos[2] + v[2] * t;
    L->p[0] = blend(px, L->p[0]);
    L->p[1] = blend(py, L->p[1]);
    L->p[2] = blend(pz, L->p[2]);
    for (int i = 0; i < 3; ++i) L->v[i] = blend(v[i], L->v[i]);
    L->a[0] = blend(-vh * w * sc, L->a[0]);
    L->a[1] = blend(vh * w * cc, L->a[1]);
    L->wz = blend(w, L->wz);
  }
  if (c.any_sturn) {
    const MaskOf<V> m = c.is_sturn;
    const bool only = c.all_sturn;  // m all true: each blend is its first operand
    auto blend = [only, m](V a, V b) { return only ? a : Select<V>(m, a, b); };
    const V one = Traits<V>::Splat(1.0);
    // RotationFrom(1, 0, cc, sc): the same products, zeros included.
    const V R[9] = {cc * 1.0, -sc, cc * 0.0, sc * 1.0, cc, sc * 0.0, -zero, zero, one};
    for (int i = 0; i < 9; ++i) L->R[i] = blend(R[i], L->R[i]);
    const V chidot = c.sturn_aw * c1;
    L->v[0] = blend(c.speed * cc, L->v[0]);
    L->v[1] = blend(c.speed * sc, L->v[1]);
    L->v[2] = blend(zero, L->v[2]);
    L->a[0] = blend(-c.speed * sc * chidot, L->a[0]);
    L->a[1] = blend(c.speed * cc * chidot, L->a[1]);
    L->wz = blend(chidot, L->wz);
    V c_int = c.bessel0 * t;
    V s_int = zero;
    V cn = c1, sn = s1;
    for (int n = 1; n < c.max_terms; ++n) {
      if (n % 2 == 0) {
        const V sum = c_int + c.series[n] * sn;
        c_int = c.term_all[n] ? sum : Select<V>(c.term_on[n], sum, c_int);
      } else {
        const V sum = s_int + c.series[n] * (1.0 - cn);
        s_int = c.term_all[n] ? sum : Select<V>(c.term_on[n], sum, s_int);
      }
      const V cn1 = cn * c1 - sn * s1;
      const V sn1 = sn * c1 + cn * s1;
      cn = cn1;
      sn = sn1;
    }
    L->p[0] = blend(c.pos[0] + c.speed * (c.cc0 * c_int - c.sc0 * s_int), L->p[0]);
    L->p[1] = blend(c.pos[1] + c.speed * (c.sc0 * c_int + c.cc0 * s_int), L->p[1]);
    L->p[2] = blend(c.pos[2] + c.speed * 0.0, L->p[2]);
  }
}

/// Disturbance::Eval(t) in every lane.
template <class V>
inline void EvalWind(const LaneConst<V>& c, V t, V w[3]) {
  for (int i = 0; i < 3; ++i) {
    w[i] = c.w_const[i];
    if (c.any_gust) {
      const V gusty = c.w_const[i] + c.gust_amp[i] * Sin<V>(c.gust_w[i] * t + c.gust_phase[i]);
      w[i] = c.all_gust[i] ? gusty : Select<V>(c.gust[i], gusty, w[i]);
    }
  }
}

/// Sat(x, limit).
template <class V>
inline V SatL(V x, V limit) {
  return Select<V>(x > limit, limit, Select<V>(x < -limit, -limit, x));
}

/// Derivatives() in every lane. kGeneral: the frame, the switching law and the filter limits
/// are read from `s`; otherwise they are the paper's (inertial, tanh, no limits). kObserve:
/// also fill the sample for the observer.
template <class V, bool kGeneral, bool kObserve, class LL>
__attribute__((always_inline)) inline void LaneDerivatives(const GroupShared& s, const LaneConst<V>& c, const LL& l,
                            const V w[3], const V* x, V* dx, SampleLanes<V>* out) {
  const V zero = Traits<V>::Splat(0.0);
  // LL is LeaderLanes (computed in the loop) or ForcingLanes (tabulated, inertial frame only).
  constexpr bool kForcing = std::is_same<LL, ForcingLanes<V>>::value;
  const bool leader_frame = !kForcing && kGeneral && s.leader_frame;
  // EvalRing.
  const V pd[3] = {x[0] - l.p[0], x[1] - l.p[1], x[2] - l.p[2]};
  V q[3];
  if constexpr (kForcing) {
    for (int i = 0; i < 3; ++i) q[i] = pd[i] - l.rc[i];
  } else {
    if (leader_frame) {
      for (int i = 0; i < 3; ++i)
        q[i] = (l.R[i] * pd[0] + l.R[3 + i] * pd[1] + l.R[6 + i] * pd[2]) - c.center[i];
    } else if (c.all_straight) {
      for (int i = 0; i < 3; ++i) q[i] = pd[i] - c.Rc0[i];
    } else {
      for (int i = 0; i < 3; ++i)
        q[i] = pd[i] - RotatedCentre<V>(l.R, c.center, i);
    }
  }
  const V f1 = q[0] * q[0];
  const V f2 = q[1] * q[1] + q[2] * q[2] - c.rr;
  // ReferenceVelocity.
  const V ax = f1 / (s.mu1 + s.mu2 * q[0] * q[0]);
  const V ayz = f2 / (s.mu1 + s.mu2 * (q[1] * q[1] + q[2] * q[2]));
  V vref[3] = {-q[0] * ax, -q[1] * ayz, -q[2] * ayz};
  if constexpr (!kForcing) {
    if (leader_frame) {
      const V v0 = vref[0], v1 = vref[1], v2 = vref[2];
      for (int i = 0; i < 3; ++i) vref[i] = l.R[3 * i] * v0 + l.R[3 * i + 1] * v1 + l.R[3 * i + 2] * v2;
    }
  }
  if (s.cap) {
    const V n2 = vref[0] * vref[0] + vref[1] * vref[1] + vref[2] * vref[2];
    const MaskOf<V> over = n2 > s.vref_max * s.vref_max;
    const V scale = s.vref_max / Traits<V>::Sqrt(n2);
    for (int i = 0; i < 3; ++i) vref[i] = Select<V>(over, vref[i] * scale, vref[i]);
  }
  if (c.any_ff) {
    // RingFeedForward: cross(omega, b), omega = (0, 0, wz), zeros included.
    V b[3];
    if constexpr (kForcing) {
      for (int i = 0; i < 3; ++i) b[i] = l.rc[i];
    } else {
      if (leader_frame) {
        b[0] = pd[0], b[1] = pd[1], b[2] = pd[2];
      } else {
        for (int i = 0; i < 3; ++i)
          b[i] = RotatedCentre<V>(l.R, c.center, i);
      }
    }
    const V ff[3] = {zero * b[2] - l.wz * b[1], l.wz * b[0] - zero * b[2], zero * b[1] - zero * b[0]};
    for (int i = 0; i < 3; ++i) vref[i] = Select<V>(c.feedforward, vref[i] + ff[i], vref[i]);
  }
  V sv[3];
  for (int i = 0; i < 3; ++i) sv[i] = (x[3 + i] - l.v[i]) - vref[i] + x[6 + i];
  // Command filter.
  const double two_zw = 2.0 * s.zeta * s.wn;
  const double gain = s.wn / (2.0 * s.zeta);
  V dx2[3];
  if (kGeneral && s.limits) {
    const V mlim = Traits<V>::Splat(s.magnitude_limit), rlim = Traits<V>::Splat(s.rate_limit);
    for (int i = 0; i < 3; ++i) {
      const V target = SatL<V>(vref[i], mlim);
      const V rate = SatL<V>(gain * (target - x[9 + i]), rlim);
      dx2[i] = two_zw * (rate - x[12 + i]);
    }
  } else {
    for (int i = 0; i < 3; ++i) dx2[i] = two_zw * (gain * (vref[i] - x[9 + i]) - x[12 + i]);
  }
  // Controller.
  V sw[3];
  if (kGeneral && s.sign_switching) {
    const V one = Traits<V>::Splat(1.0);
    for (int i = 0; i < 3; ++i)
      sw[i] = Select<V>(sv[i] > 0.0, one, Select<V>(sv[i] < 0.0, -one, zero));
  } else {
    for (int i = 0; i < 3; ++i) sw[i] = Tanh<V>(s.beta * sv[i]);
  }
  const double k = s.k, k2 = s.k2, k3 = s.k3;
  V ud[3], u[3], dxi[3];
  for (int i = 0; i < 3; ++i) {
    ud[i] = l.a[i] + x[12 + i] + k * x[6 + i] - k2 * sv[i] - k3 * sw[i];
    u[i] = SatL<V>(ud[i], c.ubar[i]);
    dxi[i] = -k * x[6 + i] + (ud[i] - u[i]);
  }
  for (int i = 0; i < 3; ++i) {
    dx[i] = x[3 + i];
    dx[3 + i] = u[i] + w[i];
    dx[6 + i] = dxi[i];
    dx[9 + i] = x[12 + i];
    dx[12 + i] = dx2[i];
  }
  if constexpr (kObserve) {
    for (int i = 0; i < 3; ++i) {
      out->q[i] = q[i];
      out->ud[i] = ud[i];
      out->u[i] = u[i];
    }
    out->f2 = f2;
    out->xi = x + 6;
  }
}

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

/// The loop's leader and wind, computed at each stage time (any frame).
template <class V>
class ComputedForcing {
 public:
  using Leader = LeaderLanes<V>;
  explicit ComputedForcing(const LaneConst<V>& c) : c_(c) {
    EvalLeader<V>(c_, Traits<V>::Splat(0.0), &ex_[0]);
    EvalWind<V>(c_, Traits<V>::Splat(0.0), wind_[0]);
  }
  /// The half step and the next step of step k (t = k dt).
  __attribute__((always_inline)) void Step(long k, double t, double half, double dt) {
    const V th = Traits<V>::Splat(t + half);
    const V t1 = Traits<V>::Splat(static_cast<double>(k + 1) * dt);
    EvalLeader<V>(c_, th, &exh_);
    EvalWind<V>(c_, th, windh_);
    EvalLeader<V>(c_, t1, &ex_[1 - cur_]);
    EvalWind<V>(c_, t1, wind_[1 - cur_]);
  }
  const Leader& now() const { return ex_[cur_]; }
  const V* wind_now() const { return wind_[cur_]; }
  const Leader& half() const { return exh_; }
  const V* wind_half() const { return windh_; }
  const Leader& next() const { return ex_[1 - cur_]; }
  const V* wind_next() const { return wind_[1 - cur_]; }
  void Advance() { cur_ = 1 - cur_; }

 private:
  const LaneConst<V>& c_;
  Leader ex_[2], exh_;
  V wind_[2][3], windh_[3];
  int cur_ = 0;
};

/// The loop's leader and wind read from the group's forcing table (BuildForcingT): the same
/// values. kFull: the whole leader is tabulated; else the leaders are straight (computed here
/// as EvalLeader() does) and only the wind is tabulated.
template <class V, bool kFull>
class TabulatedForcing {
 public:
  using Leader = ForcingLanes<V>;
  TabulatedForcing(const LaneConst<V>& c, const double* table) : c_(c), table_(table) {
    Load(0, Traits<V>::Splat(0.0), &f_[0]);
  }
  __attribute__((always_inline)) void Step(long k, double t, double half, double dt) {
    Load(2 * k + 1, Traits<V>::Splat(t + half), &fh_);
    Load(2 * k + 2, Traits<V>::Splat(static_cast<double>(k + 1) * dt), &f_[1 - cur_]);
  }
  const Leader& now() const { return f_[cur_]; }
  const V* wind_now() const { return f_[cur_].w; }
  const Leader& half() const { return fh_; }
  const V* wind_half() const { return fh_.w; }
  const Leader& next() const { return f_[1 - cur_]; }
  const V* wind_next() const { return f_[1 - cur_].w; }
  void Advance() { cur_ = 1 - cur_; }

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
  Leader f_[2], fh_;
  int cur_ = 0;
};

/// Simulate() for up to W lanes (count <= W; unused lanes repeat lane 0 and are ignored), with
/// the observer called at every step boundary. status[j] receives lane j's SimStatus
/// (termination as int, steps, t_end).
template <class V, bool kGeneral, class Forcing, class Observer>
void SimulateLanesT(const GroupShared& s, const LaneConst<V>& c, const LaneScenario* const* lanes,
                    int count, LaneCheckFn check, Forcing& forcing, Observer& obs,
                    LaneResult* result) {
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
    LaneDerivatives<V, kGeneral, true>(s, c, forcing.now(), forcing.wind_now(), x.x, k1, &sample);
    obs.Observe(k, sample);
    if (k == n) break;
    forcing.Step(k, t, half, dt);
    const auto& lh = forcing.half();
    const auto& l1 = forcing.next();
    for (int i = 0; i < 15; ++i) y[i] = x.x[i] + half * k1[i];
    LaneDerivatives<V, kGeneral, false>(s, c, lh, forcing.wind_half(), y, k2, nullptr);
    for (int i = 0; i < 15; ++i) y[i] = x.x[i] + half * k2[i];
    LaneDerivatives<V, kGeneral, false>(s, c, lh, forcing.wind_half(), y, k3, nullptr);
    for (int i = 0; i < 15; ++i) y[i] = x.x[i] + dt * k3[i];
    LaneDerivatives<V, kGeneral, false>(s, c, l1, forcing.wind_next(), y, k4, nullptr);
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

template <class V, bool kGeneral, class Observer>
void SimulateLanesF(const GroupShared& s, const LaneConst<V>& c, const LaneScenario* const* lanes,
                    int count, LaneCheckFn check, const double* forcing, Observer& obs,
                    LaneResult* result) {
  const int fields = forcing != nullptr ? ForcingFields<V>(s, c) : 0;
  if (fields == kForcingFull) {
    TabulatedForcing<V, true> f(c, forcing);
    SimulateLanesT<V, kGeneral>(s, c, lanes, count, check, f, obs, result);
  } else if (fields == kForcingWind) {
    TabulatedForcing<V, false> f(c, forcing);
    SimulateLanesT<V, kGeneral>(s, c, lanes, count, check, f, obs, result);
  } else {
    ComputedForcing<V> f(c);
    SimulateLanesT<V, kGeneral>(s, c, lanes, count, check, f, obs, result);
  }
}

/// `forcing`: the group's table from BuildForcing() (same lanes, same shared part), or nullptr
/// to compute the leader and the wind in the loop. The same bits either way.
template <class V, class Observer>
void SimulateLanes(const GroupShared& s, const LaneScenario* const* lanes, int count,
                   LaneCheckFn check, const double* forcing, Observer& obs, LaneResult* result) {
  LaneConst<V> c{};  // value-initialised: else GCC 12 warns -Wmaybe-uninitialized (falsely)
  BuildConst<V>(lanes, count, &c);
  const bool general = s.leader_frame || s.sign_switching || s.limits;
  if (general) {
    SimulateLanesF<V, true>(s, c, lanes, count, check, forcing, obs, result);
  } else {
    SimulateLanesF<V, false>(s, c, lanes, count, check, forcing, obs, result);
  }
}

/// The size (doubles) of the group's forcing table, 0 if nothing is tabulated for it.
template <class V>
size_t ForcingSize(const GroupShared& s, const LaneScenario* const* lanes, int count) {
  LaneConst<V> c{};
  BuildConst<V>(lanes, count, &c);
  return static_cast<size_t>(ForcingFields<V>(s, c)) * Traits<V>::kWidth *
         static_cast<size_t>(2 * s.steps + 1);
}

/// Fills the group's forcing table (ForcingSize() doubles).
template <class V>
void BuildForcing(const GroupShared& s, const LaneScenario* const* lanes, int count, double* out) {
  LaneConst<V> c{};
  BuildConst<V>(lanes, count, &c);
  const int fields = ForcingFields<V>(s, c);
  if (fields > 0) BuildForcingT<V>(s, c, fields, out);
}

}  // namespace
}  // namespace lane
}  // namespace ringtune
