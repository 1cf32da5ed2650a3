// The closed loop's equations, each written once over a lane type V (a double, or a SIMD vector
// of doubles from core/lanes_x86.h), in the Drake DoCalcTimeDerivatives<T> spirit, and
// LaneDerivatives() composed from them. The simulator (core/kernel.h) runs them at every width,
// so a lane's trajectory is the width-1 one by construction; docs/model.md maps each equation
// of the paper to its function here. Elementwise IEEE operations in one fixed order, selects in
// place of branches and the lane math of lane_math.h: every width computes the same bits.
// Internal linkage throughout (see lane_math.h).
#pragma once

#include <type_traits>

#include "core/kernel_exogenous.h"
#include "core/lane_data.h"
#include "core/lane_math.h"

namespace ringtune {
namespace lane {
namespace {

/// The exogenous inputs at one stage time, as LaneDerivatives() reads them in the inertial
/// frame: the leader's p, v, a (a_z is +0 for every kind), wz, R c (the ring centre rotated as
/// RingOffsetInertial() rotates it) and the wind. From a forcing table, or computed for a
/// straight group.
template <class V>
struct ForcingLanes {
  V p[3], v[3], a[3], rc[3], wz, w[3];
};

/// What the observer sees at a step boundary: the outputs of the loop at (t_k, x_k) (model.h's
/// Outputs) and the state itself.
template <class V>
struct SampleLanes {
  V q[3], f1, f2, vref[3], s[3], ud[3], u[3];
  const V* x;  // p, v, xi, x1, x2 (xi at x + 6)
};

/// (7)-(8), inertial frame: q = p_d - R c^L, from R c^L (rc).
template <class V>
inline void RingOffsetInertial(const V pd[3], const V rc[3], V q[3]) {
  for (int i = 0; i < 3; ++i) q[i] = pd[i] - rc[i];
}

/// (7)-(8), leader frame: q = R^T p_d - c^L.
template <class V>
inline void RingOffsetLeader(const V* R, const V pd[3], const V* center, V q[3]) {
  for (int i = 0; i < 3; ++i)
    q[i] = (R[i] * pd[0] + R[3 + i] * pd[1] + R[6 + i] * pd[2]) - center[i];
}

/// The residuals f1 = q_x^2 and f2 = q_y^2 + q_z^2 - Rr^2 (rr = Rr^2).
template <class V>
inline void RingResiduals(const V q[3], V rr, V* f1, V* f2) {
  *f1 = q[0] * q[0];
  *f2 = q[1] * q[1] + q[2] * q[2] - rr;
}

/// The radial channel rho - Rr (rho = sqrt(q_y^2 + q_z^2)) and the ring error
/// e = sqrt(q_x^2 + (rho - Rr)^2), the distance from q to the nearest point of the ring.
template <class V>
inline void RingChannels(const V q[3], V radius, V* radial, V* error) {
  const V rho = Traits<V>::Sqrt(q[1] * q[1] + q[2] * q[2]);
  *radial = rho - radius;
  *error = Traits<V>::Sqrt(q[0] * q[0] + *radial * *radial);
}

/// The reference velocity (11), v_ref = -(mu1 I + mu2 J^T J)^-1 J^T f, in the ring's
/// coordinates. The 3x3 system is solved exactly, not inverted numerically: there J_q^T J_q is
/// block-diagonal, an x block q_x^2 and a y-z block g g^T with g = (q_y, q_z), so
/// M = mu1 I + mu2 J_q^T J_q is diagonal in x and a rank-one update of mu1 I in y-z, and
/// Sherman-Morrison gives M^-1 g = g / (mu1 + mu2 |g|^2) with no loss of symmetry:
///   v_q = -( q_x f1 / (mu1 + mu2 q_x^2),  g f2 / (mu1 + mu2 |g|^2) ).
/// In the leader frame J = J_q R^T and M^-1 = R (mu1 I + mu2 J_q^T J_q)^-1 R^T, so
/// v_ref = R v_q. Tests check this against a general symmetric solve. @pre mu1 > 0, mu2 >= 0.
template <class V, class G>
inline void ReferenceInRing(const V q[3], V f1, V f2, G mu1, G mu2, V v[3]) {
  const V ax = f1 / (mu1 + mu2 * q[0] * q[0]);
  const V ayz = f2 / (mu1 + mu2 * (q[1] * q[1] + q[2] * q[2]));
  v[0] = -q[0] * ax;
  v[1] = -q[1] * ayz;
  v[2] = -q[2] * ayz;
}

/// |v| <= vmax: v scaled by vmax / |v| where |v|^2 > vmax^2.
template <class V, class G>
inline void CapNorm(V v[3], G vmax) {
  const V n2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  const MaskOf<V> over = n2 > vmax * vmax;
  const V scale = vmax / Traits<V>::Sqrt(n2);
  for (int i = 0; i < 3; ++i) v[i] = Select<V>(over, v[i] * scale, v[i]);
}

/// a x b. The feed-forward term of the reference is omega x b: the velocity, relative to the
/// leader, at which the ring carries the point p_d along (dR/dt = [omega]_x R), so that
/// v_ref + term makes q follow the flow of (11) whatever the leader's rotation:
///   inertial frame, q = p_d - R c^L:    dq/dt = (v_f - v_l) - dR/dt c^L, so b = R c^L;
///   leader frame,   q = R^T p_d - c^L:  dq/dt = R^T ((v_f - v_l) - omega x p_d), so b = p_d.
template <class V>
inline void Cross(const V a[3], const V b[3], V out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

/// Sat(x, limit): the value clipped to [-limit, limit].
template <class V>
inline V SatL(V x, V limit) {
  return Select<V>(x > limit, limit, Select<V>(x < -limit, -limit, x));
}

/// The command filter's dx2 on one axis, from its target v_ref and state (x1, x2):
/// 2 zeta wn (Sat(wn / (2 zeta) (Sat(v_ref, S_M) - x1), S_R) - x2). kLimits false: both limits
/// are +inf, where Sat is the identity (NaN and inf included), so it is left out.
template <class V, bool kLimits>
inline V FilterRate(double two_zw, double gain, double mlim, double rlim, V vref, V x1, V x2) {
  if constexpr (kLimits) {
    const V target = SatL<V>(vref, Traits<V>::Splat(mlim));
    const V rate = SatL<V>(gain * (target - x1), Traits<V>::Splat(rlim));
    return two_zw * (rate - x2);
  } else {
    (void)mlim;
    (void)rlim;
    return two_zw * (gain * (vref - x1) - x2);
  }
}

/// The switching term tanh(beta s).
template <class V>
inline V SwitchTanh(double beta, V s) {
  return Tanh<V>(beta * s);
}

/// The switching term sign(s) (0 at 0 and for NaN).
template <class V>
inline V SwitchSign(V s) {
  const V one = Traits<V>::Splat(1.0), zero = Traits<V>::Splat(0.0);
  return Select<V>(s > 0.0, one, Select<V>(s < 0.0, -one, zero));
}

/// One axis of the controller: the designed control (20)
///   ud = a_l + x2 + k xi - k2 s - k3 sw,
/// its saturation (16) u = Sat(ud, ubar) and the anti-windup (15) dxi = -k xi + (ud - u).
template <class V>
inline void Control(double k, double k2, double k3, V a_l, V x2, V xi, V s, V sw, V ubar, V* ud,
                    V* u, V* dxi) {
  *ud = a_l + x2 + k * xi - k2 * s - k3 * sw;
  *u = SatL<V>(*ud, ubar);
  *dxi = -k * xi + (*ud - *u);
}

/// dx/dt of the closed loop in every lane. kGeneral: the frame, the switching law and the filter
/// limits are read from `s`; otherwise they are the paper's (inertial, tanh, no limits).
/// kObserve: also fill the sample for the observer. LL is LeaderLanes (computed) or ForcingLanes
/// (tabulated, inertial frame only), with the disturbance w at the same time.
template <class V, bool kGeneral, bool kObserve, class LL>
__attribute__((always_inline)) inline void LaneDerivatives(const GroupShared& s,
                                                           const LaneConst<V>& c, const LL& l,
                                                           const V* x, V* dx, SampleLanes<V>* out) {
  const V zero = Traits<V>::Splat(0.0);
  constexpr bool kForcing = std::is_same<LL, ForcingLanes<V>>::value;
  const bool leader_frame = !kForcing && kGeneral && s.leader_frame;
  // The ring residuals (7)-(8).
  const V pd[3] = {x[0] - l.p[0], x[1] - l.p[1], x[2] - l.p[2]};
  V q[3], rc[3] = {zero, zero, zero};
  if constexpr (kForcing) {
    for (int i = 0; i < 3; ++i) rc[i] = l.rc[i];
  } else {
    if (!leader_frame) {
      for (int i = 0; i < 3; ++i)
        rc[i] = c.all_straight ? c.Rc0[i] : RotatedCentre<V>(l.R, c.center, i);
    }
  }
  if constexpr (!kForcing) {
    if (leader_frame) RingOffsetLeader<V>(l.R, pd, c.center, q);
  }
  if (!leader_frame) RingOffsetInertial<V>(pd, rc, q);
  V f1, f2;
  RingResiduals<V>(q, c.rr, &f1, &f2);
  // The reference velocity (11), in the leader frame rotated back, then capped.
  V vref[3];
  ReferenceInRing<V>(q, f1, f2, s.mu1, s.mu2, vref);
  if constexpr (!kForcing) {
    if (leader_frame) {
      const V vq[3] = {vref[0], vref[1], vref[2]};
      for (int i = 0; i < 3; ++i) vref[i] = RotatedRow<V>(l.R, vq, i);
    }
  }
  if (s.cap) CapNorm<V>(vref, s.vref_max);
  // The feed-forward of the ring's motion, omega x (R c^L) or omega x p_d, omega = (0, 0, wz).
  if (c.any_ff) {
    const V omega[3] = {zero, zero, l.wz};
    V ff[3];
    Cross<V>(omega, leader_frame ? pd : rc, ff);
    for (int i = 0; i < 3; ++i) vref[i] = Select<V>(c.feedforward, vref[i] + ff[i], vref[i]);
  }
  // The sliding variable s = (v_f - v_l) - v_ref + xi.
  V sv[3];
  for (int i = 0; i < 3; ++i) sv[i] = (x[3 + i] - l.v[i]) - vref[i] + x[6 + i];
  // The command filter.
  const double two_zw = 2.0 * s.zeta * s.wn;
  const double gain = s.wn / (2.0 * s.zeta);
  V dx2[3];
  if (kGeneral && s.limits) {
    for (int i = 0; i < 3; ++i)
      dx2[i] = FilterRate<V, true>(two_zw, gain, s.magnitude_limit, s.rate_limit, vref[i], x[9 + i],
                                   x[12 + i]);
  } else {
    for (int i = 0; i < 3; ++i)
      dx2[i] = FilterRate<V, false>(two_zw, gain, 0.0, 0.0, vref[i], x[9 + i], x[12 + i]);
  }
  // The controller.
  V sw[3];
  if (kGeneral && s.sign_switching) {
    for (int i = 0; i < 3; ++i) sw[i] = SwitchSign<V>(sv[i]);
  } else {
    for (int i = 0; i < 3; ++i) sw[i] = SwitchTanh<V>(s.beta, sv[i]);
  }
  V ud[3], u[3], dxi[3];
  for (int i = 0; i < 3; ++i)
    Control<V>(s.k, s.k2, s.k3, l.a[i], x[12 + i], x[6 + i], sv[i], sw[i], c.ubar[i], &ud[i], &u[i],
               &dxi[i]);
  for (int i = 0; i < 3; ++i) {
    dx[i] = x[3 + i];
    dx[3 + i] = u[i] + l.w[i];
    dx[6 + i] = dxi[i];
    dx[9 + i] = x[12 + i];
    dx[12 + i] = dx2[i];
  }
  if constexpr (kObserve) {
    for (int i = 0; i < 3; ++i) {
      out->q[i] = q[i];
      out->vref[i] = vref[i];
      out->s[i] = sv[i];
      out->ud[i] = ud[i];
      out->u[i] = u[i];
    }
    out->f1 = f1;
    out->f2 = f2;
    out->x = x;
  }
}

}  // namespace
}  // namespace lane
}  // namespace ringtune
