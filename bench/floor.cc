// The floor: the paper's case 2 exactly (straight leader p_l = p0 + V t e1, inertial ring frame,
// so R = I and the ring centre is c^L), classical RK4, plain doubles, one function: no metrics,
// no Eigen, no divergence checks, no abstraction. It computes the same trajectory as ringtune
// (bench_main.cc checks p_f(T) before measuring).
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

}  // namespace ringtune_bench
