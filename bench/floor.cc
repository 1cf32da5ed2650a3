// The floor: the paper's case 2 exactly (straight leader p_l = p0 + V t e1, inertial ring frame,
// so R = I and the ring centre is c^L), classical RK4, plain doubles, one function: no metrics,
// no Eigen, no divergence checks, no abstraction. It computes the same trajectory as ringtune
// (setup.cc checks p_f(T) before measuring).
//
// Per axis i, with q = p_f - p_l - c:
//   f1 = qx^2, f2 = qy^2 + qz^2 - Rr^2
//   v_ref = -(qx f1 / (mu1 + mu2 qx^2), qy f2 / (mu1 + mu2 rho^2), qz f2 / (mu1 + mu2 rho^2))
//   s = (v_f - v_l) - v_ref + xi
//   u_d = a_l + x2 + k xi - k2 s - k3 tanh(beta s)   (a_l = 0),  u = sat(u_d)
//   dp = v, dv = u, dxi = -k xi + (u_d - u), dx1 = x2, dx2 = wn^2 (v_ref - x1) - 2 zeta wn x2
#include "bench/floor.h"

#include <cmath>

namespace ringtune_bench {

void FloorSimulate(const FloorParams& P, double p_out[3]) {
  const double dt = P.dt, half = 0.5 * dt, h6 = dt / 6.0;
  const double wn2 = P.wn * P.wn, two_zw = 2.0 * P.zeta * P.wn, rr2 = P.radius * P.radius;
  const double mu1 = P.mu1, mu2 = P.mu2, k = P.k, k2 = P.k2, k3 = P.k3, beta = P.beta;
  const double V = P.leader_speed;
  const double lx = P.leader_p0[0], ly = P.leader_p0[1], lz = P.leader_p0[2];
  const double cx = P.center[0], cy = P.center[1], cz = P.center[2];
  const double ux = P.ubar[0], uy = P.ubar[1], uz = P.ubar[2];

  // x = (p[3], v[3], xi[3], x1[3], x2[3]); xi(0) = 0, x1(0) = v_ref(0), x2(0) = 0.
  double x[15];
  for (int i = 0; i < 3; ++i) {
    x[i] = P.p0[i];
    x[3 + i] = P.v0[i];
    x[6 + i] = 0.0;
    x[12 + i] = 0.0;
  }
  {
    const double qx = (x[0] - lx) - cx, qy = (x[1] - ly) - cy, qz = (x[2] - lz) - cz;
    const double f1 = qx * qx, f2 = qy * qy + qz * qz - rr2;
    const double ax = f1 / (mu1 + mu2 * qx * qx), ayz = f2 / (mu1 + mu2 * (qy * qy + qz * qz));
    x[9] = -qx * ax, x[10] = -qy * ayz, x[11] = -qz * ayz;
  }

  // The closed loop's right-hand side at (t, y).
  auto f = [&](double t, const double* y, double* d) {
    const double qx = (y[0] - (lx + V * t)) - cx, qy = (y[1] - ly) - cy, qz = (y[2] - lz) - cz;
    const double f1 = qx * qx, f2 = qy * qy + qz * qz - rr2;
    const double ax = f1 / (mu1 + mu2 * qx * qx), ayz = f2 / (mu1 + mu2 * (qy * qy + qz * qz));
    const double vr0 = -qx * ax, vr1 = -qy * ayz, vr2 = -qz * ayz;
    const double s0 = (y[3] - V) - vr0 + y[6], s1 = y[4] - vr1 + y[7], s2 = y[5] - vr2 + y[8];
    const double t0 = std::tanh(beta * s0), t1 = std::tanh(beta * s1), t2 = std::tanh(beta * s2);
    const double ud0 = y[12] + k * y[6] - k2 * s0 - k3 * t0;
    const double ud1 = y[13] + k * y[7] - k2 * s1 - k3 * t1;
    const double ud2 = y[14] + k * y[8] - k2 * s2 - k3 * t2;
    const double u0 = ud0 > ux ? ux : (ud0 < -ux ? -ux : ud0);
    const double u1 = ud1 > uy ? uy : (ud1 < -uy ? -uy : ud1);
    const double u2 = ud2 > uz ? uz : (ud2 < -uz ? -uz : ud2);
    d[0] = y[3], d[1] = y[4], d[2] = y[5];
    d[3] = u0, d[4] = u1, d[5] = u2;
    d[6] = -k * y[6] + (ud0 - u0), d[7] = -k * y[7] + (ud1 - u1), d[8] = -k * y[8] + (ud2 - u2);
    d[9] = y[12], d[10] = y[13], d[11] = y[14];
    d[12] = wn2 * (vr0 - y[9]) - two_zw * y[12];
    d[13] = wn2 * (vr1 - y[10]) - two_zw * y[13];
    d[14] = wn2 * (vr2 - y[11]) - two_zw * y[14];
  };

  double k1[15], k2s[15], k3s[15], k4[15], y[15];
  for (long n = 0; n < P.steps; ++n) {
    const double t = static_cast<double>(n) * dt;
    f(t, x, k1);
    for (int i = 0; i < 15; ++i) y[i] = x[i] + half * k1[i];
    f(t + half, y, k2s);
    for (int i = 0; i < 15; ++i) y[i] = x[i] + half * k2s[i];
    f(t + half, y, k3s);
    for (int i = 0; i < 15; ++i) y[i] = x[i] + dt * k3s[i];
    f(static_cast<double>(n + 1) * dt, y, k4);
    for (int i = 0; i < 15; ++i) x[i] += h6 * (k1[i] + 2.0 * k2s[i] + 2.0 * k3s[i] + k4[i]);
  }
  for (int i = 0; i < 3; ++i) p_out[i] = x[i];
}

// The mixed floor: paper_tune's batch as BM_Lanes runs it (straight, S-turn and turning
// leaders, wind and gusts; inertial ring frame, tanh, no limits, no cap), one scenario at a time,
// plain doubles and libm, no metrics, no divergence checks. The leader is evaluated once per
// stage time (t_k's is t_{k-1} + dt's of the step before), by a switch on its kind; a straight
// leader's R c is a constant. Per stage, with R = R(t) and q = (p_f - p_l) - R c:
//   v_ref = -(qx f1 / (mu1 + mu2 qx^2), qy f2 / (mu1 + mu2 rho^2), qz f2 / (mu1 + mu2 rho^2))
//   s = (v_f - v_l) - v_ref + xi,  u_d = a_l + x2 + k xi - k2 s - k3 tanh(beta s),  u = sat(u_d)
//   dp = v, dv = u + w(t), dxi = -k xi + (u_d - u), dx1 = x2,
//   dx2 = 2 zeta wn (wn / (2 zeta) (v_ref - x1) - x2)
namespace {

struct FloorLeader {
  double p[3], v[3], a[3], Rc[3];
};

/// The leader at t (LeaderModel::Eval's formulas), with R c in place of R.
inline void FloorLeaderAt(const FloorMixedParams& P, const double Rc0[3], double t,
                          FloorLeader* L) {
  const double* c = P.center;
  switch (P.kind) {
    case 0:
      for (int i = 0; i < 3; ++i) {
        L->v[i] = P.lv0[i];
        L->p[i] = P.leader_p0[i] + P.lv0[i] * t;
        L->a[i] = 0.0;
        L->Rc[i] = Rc0[i];
      }
      return;
    case 2: {
      const double w = P.turn_rate;
      const double chi = P.chi0 + w * t;
      const double cc = std::cos(chi), sc = std::sin(chi);
      const double cg = P.cg0, sg = P.sg0;
      L->v[0] = P.speed * (cc * cg), L->v[1] = P.speed * (sc * cg), L->v[2] = P.speed * -sg;
      const double vh = P.speed * cg;
      if (std::fabs(w) * (t > 1.0 ? t : 1.0) < 1e-9) {
        for (int i = 0; i < 3; ++i) L->p[i] = P.leader_p0[i] + L->v[i] * t;
      } else {
        const double mid = P.chi0 + 0.5 * w * t;
        const double chord = 2.0 * std::sin(0.5 * w * t) / w;
        L->p[0] = P.leader_p0[0] + vh * std::cos(mid) * chord;
        L->p[1] = P.leader_p0[1] + vh * std::sin(mid) * chord;
        L->p[2] = P.leader_p0[2] + L->v[2] * t;
      }
      L->a[0] = -vh * w * sc, L->a[1] = vh * w * cc, L->a[2] = 0.0;
      L->Rc[0] = cc * cg * c[0] - sc * c[1] + cc * sg * c[2];
      L->Rc[1] = sc * cg * c[0] + cc * c[1] + sc * sg * c[2];
      L->Rc[2] = -sg * c[0] + cg * c[2];
      return;
    }
    default: {  // S-turn
      const double th = P.sturn_w * t;
      const double s1 = std::sin(th), c1 = std::cos(th);
      const double chi = P.chi0 + P.amplitude * s1;
      const double chidot = P.amplitude * P.sturn_w * c1;
      const double cc = std::cos(chi), sc = std::sin(chi);
      L->v[0] = P.speed * cc, L->v[1] = P.speed * sc, L->v[2] = 0.0;
      L->a[0] = -P.speed * sc * chidot, L->a[1] = P.speed * cc * chidot, L->a[2] = 0.0;
      L->Rc[0] = cc * c[0] - sc * c[1], L->Rc[1] = sc * c[0] + cc * c[1], L->Rc[2] = c[2];
      double c_int = P.bessel0 * t, s_int = 0.0, cn = c1, sn = s1;
      for (int n = 1; n < P.terms; ++n) {
        if (n % 2 == 0) {
          c_int += P.series[n] * sn;
        } else {
          s_int += P.series[n] * (1.0 - cn);
        }
        const double cn1 = cn * c1 - sn * s1;
        sn = sn * c1 + cn * s1;
        cn = cn1;
      }
      L->p[0] = P.leader_p0[0] + P.speed * (P.cc0 * c_int - P.sc0 * s_int);
      L->p[1] = P.leader_p0[1] + P.speed * (P.sc0 * c_int + P.cc0 * s_int);
      L->p[2] = P.leader_p0[2];
      return;
    }
  }
}

}  // namespace

void FloorMixedSimulate(const FloorMixedParams& P, double p_out[3]) {
  const double dt = P.dt, half = 0.5 * dt, h6 = dt / 6.0;
  const double two_zw = 2.0 * P.zeta * P.wn, gain = P.wn / (2.0 * P.zeta);
  const double rr2 = P.radius * P.radius;
  const double mu1 = P.mu1, mu2 = P.mu2, k = P.k, k2 = P.k2, k3 = P.k3, beta = P.beta;
  const double ubar[3] = {P.ubar[0], P.ubar[1], P.ubar[2]};
  const bool gusts = P.gust_amp[0] != 0.0 || P.gust_amp[1] != 0.0 || P.gust_amp[2] != 0.0;
  double gust_w[3];
  for (int i = 0; i < 3; ++i) gust_w[i] = 2.0 * M_PI * P.gust_freq[i];
  double Rc0[3];
  for (int i = 0; i < 3; ++i)
    Rc0[i] = P.R0[3 * i] * P.center[0] + P.R0[3 * i + 1] * P.center[1] + P.R0[3 * i + 2] * P.center[2];

  auto wind = [&](double t, double w[3]) {
    for (int i = 0; i < 3; ++i) w[i] = P.w_const[i];
    if (!gusts) return;
    for (int i = 0; i < 3; ++i)
      if (P.gust_amp[i] != 0.0) w[i] += P.gust_amp[i] * std::sin(gust_w[i] * t + P.gust_phase[i]);
  };
  // The closed loop's right-hand side at (leader, wind, y).
  auto f = [&](const FloorLeader& L, const double* w, const double* y, double* d) {
    const double qx = (y[0] - L.p[0]) - L.Rc[0], qy = (y[1] - L.p[1]) - L.Rc[1],
                 qz = (y[2] - L.p[2]) - L.Rc[2];
    const double f1 = qx * qx, f2 = qy * qy + qz * qz - rr2;
    const double ax = f1 / (mu1 + mu2 * qx * qx), ayz = f2 / (mu1 + mu2 * (qy * qy + qz * qz));
    const double vr[3] = {-qx * ax, -qy * ayz, -qz * ayz};
    for (int i = 0; i < 3; ++i) {
      const double s = (y[3 + i] - L.v[i]) - vr[i] + y[6 + i];
      const double ud = L.a[i] + y[12 + i] + k * y[6 + i] - k2 * s - k3 * std::tanh(beta * s);
      const double u = ud > ubar[i] ? ubar[i] : (ud < -ubar[i] ? -ubar[i] : ud);
      d[i] = y[3 + i];
      d[3 + i] = u + w[i];
      d[6 + i] = -k * y[6 + i] + (ud - u);
      d[9 + i] = y[12 + i];
      d[12 + i] = two_zw * (gain * (vr[i] - y[9 + i]) - y[12 + i]);
    }
  };

  double x[15];
  for (int i = 0; i < 15; ++i) x[i] = P.x0[i];
  FloorLeader l0, lh, l1;
  double w0[3], wh[3], w1[3];
  FloorLeaderAt(P, Rc0, 0.0, &l0);
  wind(0.0, w0);
  double k1[15], k2s[15], k3s[15], k4[15], y[15];
  for (long n = 0; n < P.steps; ++n) {
    const double t = static_cast<double>(n) * dt;
    const double t1 = static_cast<double>(n + 1) * dt;
    FloorLeaderAt(P, Rc0, t + half, &lh);
    wind(t + half, wh);
    FloorLeaderAt(P, Rc0, t1, &l1);
    wind(t1, w1);
    f(l0, w0, x, k1);
    for (int i = 0; i < 15; ++i) y[i] = x[i] + half * k1[i];
    f(lh, wh, y, k2s);
    for (int i = 0; i < 15; ++i) y[i] = x[i] + half * k2s[i];
    f(lh, wh, y, k3s);
    for (int i = 0; i < 15; ++i) y[i] = x[i] + dt * k3s[i];
    f(l1, w1, y, k4);
    for (int i = 0; i < 15; ++i) x[i] += h6 * (k1[i] + 2.0 * k2s[i] + 2.0 * k3s[i] + k4[i]);
    l0 = l1;
    for (int i = 0; i < 3; ++i) w0[i] = w1[i];
  }
  for (int i = 0; i < 3; ++i) p_out[i] = x[i];
}

}  // namespace ringtune_bench
