// The leader's kinematics and the disturbance, written once over a lane type V (a double, or a
// SIMD vector of doubles from core/lanes_x86.h): LeaderModel::Eval() is EvalLeader() at width 1,
// and the simulator runs both at every width.
//
// Per lane there is no branch: the leader kind and the gusts are blends under per-lane masks (a
// kind no lane of the group has is not computed). Internal linkage throughout (see
// lane_math.h).
#pragma once

#include "core/lane_data.h"
#include "core/lane_math.h"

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
  V Rc0[3];          // R0 * c, for an all-straight group in the inertial frame
};

/// Row i of R b, R row-major (9 entries), each row summed left to right: (r0 b0 + r1 b1) + r2 b2.
template <class V>
inline V RotatedRow(const V* R, const V* b, int i) {
  return R[3 * i] * b[0] + R[3 * i + 1] * b[1] + R[3 * i + 2] * b[2];
}

/// Row i of R c: the ring centre rotated into the inertial frame.
template <class V>
inline V RotatedCentre(const V* R, const V* center, int i) {
  return RotatedRow<V>(R, center, i);
}

/// R = Rz(chi) Ry(gamma) (6), row-major, from the cosines and sines of gamma and chi.
template <class V>
inline void Rotation(V cg, V sg, V cc, V sc, V* R) {
  const V r[9] = {cc * cg, -sc, cc * sg, sc * cg, cc, sc * sg, -sg, Traits<V>::Splat(0.0), cg};
  for (int i = 0; i < 9; ++i) R[i] = r[i];
}

/// The exogenous inputs at one time: the leader (LeaderState; R row-major, chi the course angle,
/// wz = dchi/dt, the frame's angular velocity being (0, 0, wz)) and the disturbance w.
template <class V>
struct LeaderLanes {
  V p[3], v[3], a[3], R[9], wz, chi, w[3];
};

template <class V>
V FromLanes(const LaneScenario* const* lanes, int count, double LaneScenario::*field) {
  V v = Traits<V>::Splat(0.0);
  for (int j = 0; j < Traits<V>::kWidth; ++j)
    Traits<V>::Set(&v, j, lanes[j < count ? j : 0]->*field);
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
    // w(t) = constant + amplitude sin((2 pi f) t + phase): (2 pi) f once, here.
    c->gust_w[i] = (2.0 * M_PI) * FromLanesAt<V>(lanes, count, &LaneScenario::gust_freq, i);
    c->gust_phase[i] = FromLanesAt<V>(lanes, count, &LaneScenario::gust_phase, i);
    const int axis = i;
    c->gust[i] = MaskFrom<V>(lanes, count, [axis](const LaneScenario& l) { return l.gust[axis]; });
    c->all_gust[i] = true;
    for (int j = 0; j < W; ++j)
      c->all_gust[i] = c->all_gust[i] && lanes[j < count ? j : 0]->gust[axis];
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
    c->term_on[n] = MaskFrom<V>(
        lanes, count, [nn](const LaneScenario& l) { return l.kind == 1 && nn < l.terms; });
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
}

/// The leader's kinematics at t in every lane, each by its own kind (core/leader.h states the
/// formulas; LeaderModel::Eval() is this function at width 1).
template <class V>
__attribute__((always_inline)) inline void EvalLeader(const LaneConst<V>& c, V t,
                                                      LeaderLanes<V>* L) {
  const V zero = Traits<V>::Splat(0.0);
  // Straight.
  for (int i = 0; i < 9; ++i) L->R[i] = c.R0[i];
  for (int i = 0; i < 3; ++i) {
    L->v[i] = c.v0[i];
    L->p[i] = c.pos[i] + c.v0[i] * t;
    L->a[i] = zero;
  }
  L->wz = zero;
  L->chi = c.chi0;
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
  L->chi = c.all_straight ? c.chi0 : Select<V>(c.is_straight, c.chi0, chi);
  V sc, cc;
  SinCos<V>(chi, &sc, &cc);
  if (c.any_turn) {
    const MaskOf<V> m = c.is_turn;
    const bool only = c.all_turn;  // m all true: each blend is its first operand
    auto blend = [only, m](V a, V b) { return only ? a : Select<V>(m, a, b); };
    const V w = c.turn_rate;
    V R[9];
    Rotation<V>(c.cg0, c.sg0, cc, sc, R);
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
    V R[9];  // gamma = 0: the products with cos 0 = 1 and sin 0 = 0, zeros included
    Rotation<V>(Traits<V>::Splat(1.0), zero, cc, sc, R);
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

/// The disturbance w(t) = constant + amplitude .* sin(2 pi f .* t + phase) in every lane.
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

}  // namespace
}  // namespace lane
}  // namespace ringtune
