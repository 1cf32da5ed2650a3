// The closed loop's formulas (core/model.h): |u_i| <= ubar_i at every sample of the paper cases
// and at random states, Derivatives() against the spec's formulas written out independently,
// and the command filter's limits.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "ringtune/core/model.h"
#include "ringtune/core/simulate.h"
#include "tests/core_paper_cases.h"
#include "tests/core_series.h"
#include "tests/core_scalar.h"

namespace ringtune {
namespace {

// ---------------------------------------------------------------------------------------------
// Saturation (16) and the loop's formulas.

TEST(CoreSaturation, EverySampleOfThePaperCases) {
  const Vec3 ubar = PaperCase2Damped().plant.controller.ubar;
  for (const Series* s : {&Case1(), &Case2(), &Sturn()}) {
    int active = 0;
    for (size_t i = 0; i < s->size(); ++i) {
      for (int a = 0; a < 3; ++a) {
        ASSERT_LE(std::fabs(s->u[i][a]), ubar[a]) << "t=" << s->t[i] << " axis " << a;
        if (std::fabs(s->ud[i][a]) > ubar[a]) {
          ASSERT_EQ(std::fabs(s->u[i][a]), ubar[a]);
          ASSERT_EQ(std::signbit(s->u[i][a]), std::signbit(s->ud[i][a]));
          ++active;
        } else {
          ASSERT_EQ(s->u[i][a], s->ud[i][a]);
        }
      }
    }
    EXPECT_GT(active, 0);  // the limit is exercised in every case
  }
}

struct RandomLoopPoint {
  Plant plant;
  Gains gains;
  State x;
  double t = 0.0;
};

RandomLoopPoint DrawLoopPoint(std::mt19937* rng, int i) {
  auto U = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(*rng); };
  auto V3 = [&](double r) { return Vec3(U(-r, r), U(-r, r), U(-r, r)); };
  RandomLoopPoint pt;
  const PaperCase base = (i % 3 == 0) ? PaperCase1Gradient() : (i % 3 == 1) ? PaperCase2Damped() : PaperSturn();
  pt.plant = base.plant;
  pt.plant.ring.frame = (i % 2 == 0) ? RingFrame::kInertial : RingFrame::kLeader;
  pt.plant.ring.radius = U(1.0, 30.0);
  pt.plant.ring.center = V3(20.0);
  pt.plant.controller.ubar = Vec3(U(0.5, 20.0), U(0.5, 20.0), U(0.5, 20.0));
  pt.plant.controller.switching = (i % 4 < 2) ? Switching::kTanh : Switching::kSign;
  pt.plant.controller.beta = U(0.5, 20.0);
  pt.plant.filter.wn = U(2.0, 40.0);
  pt.plant.filter.zeta = U(0.3, 1.5);
  if (i % 5 == 0) {
    pt.plant.disturbance.constant = V3(2.0);
    pt.plant.disturbance.gust_amplitude = V3(1.0);
    pt.plant.disturbance.gust_frequency = Vec3(U(0, 1), U(0, 1), U(0, 1));
    pt.plant.disturbance.gust_phase = V3(3.0);
  }
  pt.gains.mu1 = U(0.1, 50.0);
  pt.gains.mu2 = (i % 7 == 0) ? 0.0 : U(0.0, 10.0);
  pt.gains.k = U(0.01, 5.0);
  pt.gains.k2 = U(0.01, 20.0);
  pt.gains.k3 = U(0.0, 5.0);
  pt.gains.vref_max = (i % 3 == 0) ? U(1.0, 40.0) : kInf;
  pt.t = U(0.0, 120.0);
  const LeaderState l = pt.plant.leader.Eval(pt.t);
  pt.x.p = l.p + V3(200.0);
  pt.x.v = l.v + V3(40.0);
  pt.x.xi = V3(50.0);
  pt.x.x1 = V3(50.0);
  pt.x.x2 = V3(50.0);
  return pt;
}

TEST(CoreSaturation, DerivativesAtRandomStates) {
  std::mt19937 rng(424242);
  int active = 0;
  for (int i = 0; i < 20000; ++i) {
    const RandomLoopPoint pt = DrawLoopPoint(&rng, i);
    const Exogenous ex = EvalExogenous(pt.plant, pt.t);
    State dx;
    Outputs out;
    Derivatives(pt.plant, pt.gains, ex, pt.x, &dx, &out);
    const Vec3& ubar = pt.plant.controller.ubar;
    for (int a = 0; a < 3; ++a) {
      ASSERT_LE(std::fabs(out.u[a]), ubar[a]) << "draw " << i << " axis " << a;
      ASSERT_EQ(out.u[a], std::clamp(out.ud[a], -ubar[a], ubar[a])) << "draw " << i;
      if (std::fabs(out.ud[a]) > ubar[a]) ++active;
    }
    ASSERT_EQ(dx.v, out.u + ex.w) << "draw " << i;  // (3) with the disturbance
    ASSERT_EQ(dx.p, pt.x.v) << "draw " << i;         // (2)
  }
  EXPECT_GT(active, 1000);
}

TEST(CoreLoop, DerivativesMatchSpecFormulas) {
  // Spec section 1, written out per axis independently of model.h.
  std::mt19937 rng(777);
  for (int i = 0; i < 20000; ++i) {
    const RandomLoopPoint pt = DrawLoopPoint(&rng, i);
    const Plant& pl = pt.plant;
    const Gains& g = pt.gains;
    const Exogenous ex = EvalExogenous(pl, pt.t);
    const LeaderState l = pl.leader.Eval(pt.t);
    State dx;
    Outputs out;
    Derivatives(pl, g, ex, pt.x, &dx, &out);

    // Ring residuals and (11) via a general solve, the cap applied afterwards.
    const Mat3 R = LeaderRotation(l.gamma, l.chi);
    const Vec3 pd = pt.x.p - l.p;
    const Vec3 q = pl.ring.frame == RingFrame::kInertial ? Vec3(pd - R * pl.ring.center)
                                                         : Vec3(R.transpose() * pd - pl.ring.center);
    const Vec2 f(q.x() * q.x(), q.y() * q.y() + q.z() * q.z() - pl.ring.radius * pl.ring.radius);
    Mat23 J;
    J << q.x(), 0, 0, 0, q.y(), q.z();
    if (pl.ring.frame == RingFrame::kLeader) J = J * R.transpose();
    const Mat3 M = g.mu1 * Mat3::Identity() + g.mu2 * J.transpose() * J;
    Vec3 vref = -M.ldlt().solve(J.transpose() * f);
    if (vref.norm() > g.vref_max) vref *= g.vref_max / vref.norm();
    const double vscale = vref.norm() + 1.0;
    ASSERT_LE((out.vref - vref).norm(), 1e-9 * vscale) << "draw " << i;
    ASSERT_NEAR(out.ring.f1, f[0], 1e-12 * (std::fabs(f[0]) + 1.0));
    ASSERT_NEAR(out.ring.f2, f[1], 1e-12 * (std::fabs(f[1]) + q.squaredNorm() + 1.0));

    const Vec3 s = (pt.x.v - l.v) - vref + pt.x.xi;  // (14), unfiltered v_ref
    ASSERT_LE((out.s - s).norm(), 1e-9 * (s.norm() + vscale)) << "draw " << i;
    const double wn = pl.filter.wn, zeta = pl.filter.zeta;
    for (int a = 0; a < 3; ++a) {
      const double sw = pl.controller.switching == Switching::kTanh
                            ? std::tanh(pl.controller.beta * out.s[a])
                            : (out.s[a] > 0 ? 1.0 : (out.s[a] < 0 ? -1.0 : 0.0));
      // (20), evaluated at the core's own s so that sign(s) cannot flip on round-off.
      const double ud = l.a[a] + pt.x.x2[a] + g.k * pt.x.xi[a] - g.k2 * out.s[a] - g.k3 * sw;
      const double uscale = std::fabs(l.a[a]) + std::fabs(pt.x.x2[a]) + g.k * std::fabs(pt.x.xi[a]) +
                            g.k2 * std::fabs(out.s[a]) + g.k3 + 1.0;
      ASSERT_NEAR(out.ud[a], ud, 1e-13 * uscale) << "draw " << i << " axis " << a;
      const double u = std::max(-pl.controller.ubar[a], std::min(pl.controller.ubar[a], out.ud[a]));
      ASSERT_EQ(out.u[a], u);
      // (15): d xi = -k xi + (u_d - u).
      ASSERT_NEAR(dx.xi[a], -g.k * pt.x.xi[a] + (out.ud[a] - u), 1e-13 * uscale) << "draw " << i;
      // Filter without limits: dx1 = x2, dx2 = wn^2 (v_ref - x1) - 2 zeta wn x2.
      ASSERT_EQ(dx.x1[a], pt.x.x2[a]);
      const double dx2 = wn * wn * (vref[a] - pt.x.x1[a]) - 2.0 * zeta * wn * pt.x.x2[a];
      const double fscale = wn * wn * (std::fabs(vref[a]) + std::fabs(pt.x.x1[a])) +
                            2.0 * zeta * wn * std::fabs(pt.x.x2[a]) + 1.0;
      ASSERT_NEAR(dx.x2[a], dx2, 1e-9 * fscale) << "draw " << i << " axis " << a;
    }
  }
}

TEST(CoreLoop, FilterLimits) {
  // dx2 = 2 zeta wn ( S_R( (wn / (2 zeta)) (S_M(v_ref) - x1) ) - x2 ).
  PaperCase c = PaperCase2Damped();
  c.plant.filter.magnitude_limit = 3.0;
  c.plant.filter.rate_limit = 7.0;
  const Exogenous ex = EvalExogenous(c.plant, 0.0);
  State x = InitialState(c.plant, c.gains);
  x.x1 = Vec3(0.5, -2.0, 2.9);
  x.x2 = Vec3(1.0, -0.5, 0.25);
  State dx;
  Outputs out;
  Derivatives(c.plant, c.gains, ex, x, &dx, &out);
  const double wn = 20.0, zeta = 0.9;
  for (int a = 0; a < 3; ++a) {
    const double target = std::clamp(out.vref[a], -3.0, 3.0);
    const double rate = std::clamp(wn / (2 * zeta) * (target - x.x1[a]), -7.0, 7.0);
    EXPECT_NEAR(dx.x2[a], 2 * zeta * wn * (rate - x.x2[a]), 1e-12) << a;
  }
}

}  // namespace
}  // namespace ringtune
