// The closed loop and its RK4 simulator (core/model.h, core/simulate.h):
//   - the spec's check values for paper_case2_damped;
//   - the paper's claims (spec section 2) on the simulated series of the three paper cases;
//   - |u_i| <= ubar_i at every sample and at random states, and Derivatives() against the spec's
//     formulas written out independently;
//   - RK4's order 4, measured on a smooth (unsaturated) configuration;
//   - bit-identical reruns;
//   - divergence handling.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ringtune/core/model.h"
#include "ringtune/core/simulate.h"
#include "tests/core_paper_cases.h"
#include "tests/core_scalar.h"

namespace ringtune {
namespace {

using test::PaperCase;
using test::PaperCase1Gradient;
using test::PaperCase2Damped;
using test::PaperSturn;

/// The per-sample series a test needs, recorded through a lambda observer.
struct Series {
  SimStatus status;
  double dt = 0.0;
  std::vector<long> k;
  std::vector<double> t, f1, f2, qx, radial, err, xi_norm;
  std::vector<char> saturated;  ///< any |u_d,i| > ubar_i
  std::vector<Vec3> u, ud;
  std::vector<double> raw;  ///< every double of every sample, in order (for bitwise comparison)
  bool all_finite = true;

  size_t size() const { return t.size(); }
  /// dt * number of samples k < N with any |u_d,i| > ubar_i (spec section 3).
  double SaturationDuration() const {
    double n = 0;
    for (size_t i = 0; i + 1 < size(); ++i) n += saturated[i] ? 1.0 : 0.0;
    return n * dt;
  }
};

void Append(std::vector<double>* raw, const Vec3& v) { raw->insert(raw->end(), v.data(), v.data() + 3); }

Series Record(const Plant& plant, const Gains& gains) {
  Series s;
  s.dt = plant.sim.dt;
  const long n = plant.sim.Steps();
  s.t.reserve(n + 1);
  s.status = Simulate(plant, gains, [&](const Sample& smp) {
    const Outputs& o = smp.out;
    s.k.push_back(smp.k);
    s.t.push_back(smp.t);
    s.f1.push_back(o.ring.f1);
    s.f2.push_back(o.ring.f2);
    s.qx.push_back(o.ring.q.x());
    s.radial.push_back(std::hypot(o.ring.q.y(), o.ring.q.z()) - plant.ring.radius);
    s.err.push_back(smp.ring_error);
    s.xi_norm.push_back(smp.x.xi.norm());
    bool sat = false;
    for (int i = 0; i < 3; ++i) sat = sat || std::fabs(o.ud[i]) > plant.controller.ubar[i];
    s.saturated.push_back(sat ? 1 : 0);
    s.u.push_back(o.u);
    s.ud.push_back(o.ud);

    const size_t before = s.raw.size();
    s.raw.push_back(smp.t);
    s.raw.push_back(smp.ring_error);
    Append(&s.raw, smp.leader.p);
    Append(&s.raw, smp.leader.v);
    Append(&s.raw, smp.leader.a);
    s.raw.insert(s.raw.end(), smp.leader.R.data(), smp.leader.R.data() + 9);
    s.raw.push_back(smp.leader.gamma);
    s.raw.push_back(smp.leader.chi);
    for (const Vec3* v : {&smp.x.p, &smp.x.v, &smp.x.xi, &smp.x.x1, &smp.x.x2, &o.ring.q, &o.vref,
                          &o.s, &o.ud, &o.u})
      Append(&s.raw, *v);
    s.raw.push_back(o.ring.f1);
    s.raw.push_back(o.ring.f2);
    for (size_t i = before; i < s.raw.size(); ++i) s.all_finite = s.all_finite && std::isfinite(s.raw[i]);
  });
  return s;
}

/// Number of indices i >= from with c[i-1] * c[i] < 0 or c[i] == 0 (spec's sign-change rule).
int SignChanges(const std::vector<double>& c, size_t from = 1) {
  int n = 0;
  for (size_t i = std::max<size_t>(from, 1); i < c.size(); ++i)
    if (c[i - 1] * c[i] < 0.0 || c[i] == 0.0) ++n;
  return n;
}

std::vector<double> SignChangeTimes(const Series& s, const std::vector<double>& c) {
  std::vector<double> ts;
  for (size_t i = 1; i < c.size(); ++i)
    if (c[i - 1] * c[i] < 0.0 || c[i] == 0.0) ts.push_back(s.t[i]);
  return ts;
}

size_t IndexAt(const Series& s, double t) { return static_cast<size_t>(std::lround(t / s.dt)); }

// The paper cases are simulated once and shared by the tests below.
const Series& Case1() {
  static const Series s = [] { const PaperCase c = PaperCase1Gradient(); return Record(c.plant, c.gains); }();
  return s;
}
const Series& Case2() {
  static const Series s = [] { const PaperCase c = PaperCase2Damped(); return Record(c.plant, c.gains); }();
  return s;
}
const Series& Sturn() {
  static const Series s = [] { const PaperCase c = PaperSturn(); return Record(c.plant, c.gains); }();
  return s;
}

// ---------------------------------------------------------------------------------------------
// Paper cases: set-up and the spec's check values.

TEST(CorePaperCases, ConfigurationsAsPinned) {
  const PaperCase c1 = PaperCase1Gradient(), c2 = PaperCase2Damped(), st = PaperSturn();
  EXPECT_EQ(c1.gains.mu1, 10.0);
  EXPECT_EQ(c1.gains.mu2, 0.0);
  EXPECT_EQ(c1.gains.vref_max, 20.0);
  EXPECT_EQ(c2.gains.mu2, 2.0);
  EXPECT_EQ(c2.gains.vref_max, kInf);
  EXPECT_EQ(c2.plant.follower.velocity, Vec3(25.0, 0.0, 0.0));
  EXPECT_EQ(st.plant.follower.position, Vec3(-320.0, -550.0, 1050.0));
  EXPECT_EQ(st.plant.leader.params().kind, LeaderKind::kSturn);
  EXPECT_EQ(st.plant.leader.params().amplitude, 0.6);
  EXPECT_EQ(st.plant.leader.params().period, 40.0);
  EXPECT_EQ(st.plant.sim.T, 120.0);
  EXPECT_EQ(c2.plant.sim.Steps(), 6000);
  EXPECT_EQ(st.plant.sim.Steps(), 12000);
}

TEST(CorePaperCases, AllRunsCompleteWithEverySample) {
  for (const Series* s : {&Case1(), &Case2(), &Sturn()}) {
    EXPECT_EQ(s->status.termination, Termination::kCompleted);
    EXPECT_FALSE(s->status.diverged());
    ASSERT_EQ(static_cast<long>(s->size()), s->status.steps + 1);
    EXPECT_TRUE(s->all_finite);
    for (size_t i = 0; i < s->size(); ++i) {
      ASSERT_EQ(s->k[i], static_cast<long>(i));
      ASSERT_EQ(s->t[i], static_cast<double>(i) * s->dt);
    }
  }
  EXPECT_EQ(Case2().status.steps, 6000);
  EXPECT_DOUBLE_EQ(Case2().status.t_end, 60.0);
  EXPECT_EQ(Sturn().status.steps, 12000);
}

TEST(CorePaperCases, InitialState) {
  const PaperCase c = PaperCase2Damped();
  const State x = InitialState(c.plant, c.gains);
  EXPECT_EQ(x.p, c.plant.follower.position);
  EXPECT_EQ(x.v, c.plant.follower.velocity);
  EXPECT_EQ(x.xi, Vec3::Zero());
  EXPECT_EQ(x.x2, Vec3::Zero());
  // x1(0) = v_ref(0): q = [-40,-20,10], f = (1600, 400) (see the lemmas test).
  EXPECT_NEAR(x.x1.x(), 40.0 * 1600.0 / 3210.0, 1e-12);
  EXPECT_NEAR(x.x1.y(), 20.0 * 400.0 / 1010.0, 1e-12);
  EXPECT_NEAR(x.x1.z(), -10.0 * 400.0 / 1010.0, 1e-12);
  EXPECT_DOUBLE_EQ(Case2().f1[0], 1600.0);
  EXPECT_DOUBLE_EQ(Case2().f2[0], 400.0);
}

TEST(CorePaperCases, Case2CheckValues) {
  // Spec section 2: f1 = 153.13, f2 = 17.983 at t = 5 s; f1 = 6.5433, f2 = 1.0348 at t = 10 s.
  const Series& s = Case2();
  const size_t k5 = 500, k10 = 1000;
  ASSERT_DOUBLE_EQ(s.t[k5], 5.0);
  ASSERT_DOUBLE_EQ(s.t[k10], 10.0);
  EXPECT_NEAR(s.f1[k5], 153.13, 1e-4 * 153.13);
  EXPECT_NEAR(s.f2[k5], 17.983, 1e-4 * 17.983);
  EXPECT_NEAR(s.f1[k10], 6.5433, 1e-4 * 6.5433);
  EXPECT_NEAR(s.f2[k10], 1.0348, 1e-4 * 1.0348);
  std::printf("case2: f1(5)=%.8g f2(5)=%.8g f1(10)=%.8g f2(10)=%.8g\n", s.f1[k5], s.f2[k5],
              s.f1[k10], s.f2[k10]);
}

// ---------------------------------------------------------------------------------------------
// The paper's claims.

TEST(CorePaperClaims, Case1OscillatesAboutTheRing) {
  const Series& s = Case1();
  const int f2_changes = SignChanges(s.f2);
  std::printf("case1: f2 sign changes %d, q_x sign changes %d, rho-Rr sign changes %d\n", f2_changes,
              SignChanges(s.qx), SignChanges(s.radial));
  EXPECT_GT(f2_changes, 1);                 // f2 changes sign more than once
  EXPECT_GE(SignChanges(s.qx), 1);          // the path passes the ring plane
  EXPECT_GE(SignChanges(s.radial), 2);      // and the ring, back and forth
  // An oscillation, not a single crossing: f2 goes both well below and well above zero after
  // its first crossing.
  const std::vector<double> ts = SignChangeTimes(s, s.f2);
  ASSERT_FALSE(ts.empty());
  const size_t c = IndexAt(s, ts.front());
  EXPECT_LT(*std::min_element(s.f2.begin() + c, s.f2.end()), -10.0);
  EXPECT_GT(s.f2[c - 1], 0.0);
}

TEST(CorePaperClaims, Case2ApproachesSmoothlyWithoutOvershoot) {
  const Series& s = Case2();
  // f2 starts at 400 and stays strictly positive to the end: it never changes sign, never
  // reaches zero, and its minimum is its approach to zero at the end.
  EXPECT_EQ(SignChanges(s.f2), 0);
  EXPECT_GT(*std::min_element(s.f2.begin(), s.f2.end()), 0.0);
  // No overshoot in either channel: q_x keeps its initial sign (negative), rho - Rr too (positive).
  ASSERT_LT(s.qx[0], 0.0);
  ASSERT_GT(s.radial[0], 0.0);
  EXPECT_LT(*std::max_element(s.qx.begin(), s.qx.end()), 0.0);
  EXPECT_GT(*std::min_element(s.radial.begin(), s.radial.end()), 0.0);
  EXPECT_EQ(SignChanges(s.qx), 0);
  EXPECT_EQ(SignChanges(s.radial), 0);
}

TEST(CorePaperClaims, Case2SaturatesOnlyAtTheStart) {
  const Series& s = Case2();
  double last_sat = -1.0;
  for (size_t i = 0; i + 1 < s.size(); ++i)
    if (s.saturated[i]) last_sat = s.t[i];
  const double duration = s.SaturationDuration();
  std::printf("case2: saturation duration %.2f s, last saturated sample t=%.2f s\n", duration, last_sat);
  ASSERT_GE(last_sat, 0.0);
  EXPECT_TRUE(s.saturated[0]);
  EXPECT_LE(last_sat, 2.0);  // every saturated sample is within the first 2 s
  EXPECT_GE(duration, 0.3);  // "for about 1 s"
  EXPECT_LE(duration, 2.0);
  // After the last saturated sample Delta u = 0 and xi decays as exp(-k t): |xi| never grows.
  const size_t k_last = IndexAt(s, last_sat);
  for (size_t i = k_last + 2; i < s.size(); ++i)
    ASSERT_LE(s.xi_norm[i], s.xi_norm[i - 1]) << "t=" << s.t[i];
  EXPECT_LT(s.xi_norm.back(), 1e-3);
  // And the decay rate is k = 0.5 / s: |xi(T)| ~ |xi(t1)| exp(-k (T - t1)).
  const size_t i1 = IndexAt(s, 10.0);
  const double predicted = s.xi_norm[i1] * std::exp(-0.5 * (60.0 - 10.0));
  EXPECT_NEAR(s.xi_norm.back(), predicted, 1e-6 * predicted);
}

TEST(CorePaperClaims, Case1SaturatesSeveralTimesLongerThanCase2) {
  const double d1 = Case1().SaturationDuration(), d2 = Case2().SaturationDuration();
  std::printf("saturation duration: case1 %.2f s, case2 %.2f s, ratio %.2f\n", d1, d2, d1 / d2);
  EXPECT_GE(d1, 2.0 * d2);
  // Case 1 also saturates again later, after its start: not only at the start.
  double last1 = 0.0;
  for (size_t i = 0; i + 1 < Case1().size(); ++i)
    if (Case1().saturated[i]) last1 = Case1().t[i];
  EXPECT_GT(last1, 2.0);
}

TEST(CorePaperClaims, Case1AndCase2ConvergeToTheRing) {
  const double tol = 0.05 * 10.0;
  for (const Series* s : {&Case1(), &Case2()}) {
    EXPECT_LT(s->err.back(), tol);
    // And they stay settled over the last 20 s.
    for (size_t i = IndexAt(*s, 40.0); i < s->size(); ++i) ASSERT_LT(s->err[i], tol) << "t=" << s->t[i];
  }
  std::printf("final ring error: case1 %.4f m, case2 %.4f m\n", Case1().err.back(), Case2().err.back());
}

TEST(CorePaperClaims, SturnApproachesSmoothlyAndTracksTheRing) {
  const Series& s = Sturn();
  const double P = 40.0, Rr = 10.0;
  const std::vector<double> ts = SignChangeTimes(s, s.f2);
  double max_after_20 = 0.0;
  for (size_t i = IndexAt(s, 20.0); i < s.size(); ++i) max_after_20 = std::max(max_after_20, s.err[i]);
  std::printf("sturn: final ring error %.4f m, max error over [20,120] s %.4f m, f2 sign changes %zu:",
              s.err.back(), max_after_20, ts.size());
  for (double t : ts) std::printf(" %.2f", t);
  std::printf("\n");
  // The approach is smooth: f2 stays positive (no radial overshoot) through the approach, and
  // the error falls below 2 m within 10 s.
  ASSERT_FALSE(ts.empty());
  EXPECT_GT(ts.front(), 25.0);
  EXPECT_LT(s.err[IndexAt(s, 10.0)], 2.0);
  // After the approach the follower stays in a neighbourhood of the ring. The ring's centre
  // R c^L swings with the leader's course (|d(R c^L)/dt| up to A (2 pi / P) |c^L| = 0.94 m/s),
  // which v_ref of (11) does not feed forward, so a forced tracking error of about 1 m remains;
  // it does not decay to zero.
  EXPECT_LT(max_after_20, 0.15 * Rr);
  EXPECT_LT(s.err.back(), 0.15 * Rr);
  // The remaining sign changes of f2 are that forced response, one per half-period of the
  // leader (case 1's free oscillation crosses every 2-4 s): no two within 0.4 P.
  for (size_t i = 1; i < ts.size(); ++i) EXPECT_GT(ts[i] - ts[i - 1], 0.4 * P) << "at t=" << ts[i];
  // The steady state is periodic with the leader: e(t + P) ~ e(t) for t >= 40 s.
  double drift = 0.0;
  const size_t np = IndexAt(s, P);
  for (size_t i = IndexAt(s, 40.0); i + np < s.size(); ++i) drift = std::max(drift, std::fabs(s.err[i + np] - s.err[i]));
  EXPECT_LT(drift, 0.1);
  // Saturation only at the start here too.
  for (size_t i = IndexAt(s, 5.0); i + 1 < s.size(); ++i) ASSERT_FALSE(s.saturated[i]) << "t=" << s.t[i];
}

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

// ---------------------------------------------------------------------------------------------
// RK4's order.

/// The full state at T as one vector.
Eigen::Matrix<double, 15, 1> FinalState(const Plant& plant, const Gains& gains) {
  Eigen::Matrix<double, 15, 1> v;
  v.setConstant(std::numeric_limits<double>::quiet_NaN());
  const long n = plant.sim.Steps();
  Simulate(plant, gains, [&](const Sample& s) {
    if (s.k != n) return;
    v << s.x.p, s.x.v, s.x.xi, s.x.x1, s.x.x2;
  });
  return v;
}

/// Runs a smooth (never saturated) version of a case at dt, dt/2 and dt/32, returns
/// err(dt) / err(dt/2).
double Rk4Ratio(PaperCase c, const char* name) {
  c.plant.controller.ubar = Vec3::Constant(1e6);  // nothing saturates
  c.plant.controller.switching = Switching::kTanh;
  c.plant.sim.T = 10.0;
  const double dt = 0.02;
  // Confirm the configuration really is smooth: no saturated sample at the coarse step.
  bool saturated = false;
  Plant coarse = c.plant;
  coarse.sim.dt = dt;
  Simulate(coarse, c.gains, [&](const Sample& s) {
    for (int a = 0; a < 3; ++a) saturated = saturated || std::fabs(s.out.ud[a]) > 1e6;
  });
  EXPECT_FALSE(saturated) << name;
  auto at = [&](double h) {
    Plant p = c.plant;
    p.sim.dt = h;
    return FinalState(p, c.gains);
  };
  const auto ref = at(dt / 32.0);
  const double e1 = (at(dt) - ref).cwiseAbs().maxCoeff();
  const double e2 = (at(dt / 2.0) - ref).cwiseAbs().maxCoeff();
  const double ratio = e1 / e2;
  std::printf("RK4 %s: err(%.3g)=%.3e err(%.3g)=%.3e ratio %.3f\n", name, dt, e1, dt / 2, e2, ratio);
  EXPECT_TRUE(ref.allFinite()) << name;
  EXPECT_GT(e2, 1e-11) << name << ": round-off would dominate";
  return ratio;
}

TEST(CoreRk4, FourthOrderStraightLeader) {
  const double ratio = Rk4Ratio(PaperCase2Damped(), "straight");
  RecordProperty("ratio", std::to_string(ratio));
  EXPECT_GE(ratio, 12.0);
  EXPECT_LE(ratio, 20.0);
}

TEST(CoreRk4, FourthOrderSturnLeader) {
  const double ratio = Rk4Ratio(PaperSturn(), "sturn");
  RecordProperty("ratio", std::to_string(ratio));
  EXPECT_GE(ratio, 12.0);
  EXPECT_LE(ratio, 20.0);
}

// ---------------------------------------------------------------------------------------------
// Determinism.

TEST(CoreDeterminism, RerunsAreBitIdentical) {
  for (int which = 0; which < 3; ++which) {
    const PaperCase c = which == 0 ? PaperCase1Gradient() : which == 1 ? PaperCase2Damped() : PaperSturn();
    const Series a = Record(c.plant, c.gains);
    const Series b = Record(c.plant, c.gains);
    const Series& cached = which == 0 ? Case1() : which == 1 ? Case2() : Sturn();
    ASSERT_EQ(a.raw.size(), b.raw.size());
    ASSERT_EQ(a.raw.size(), cached.raw.size());
    ASSERT_GT(a.raw.size(), 6000u * 50u);
    EXPECT_EQ(std::memcmp(a.raw.data(), b.raw.data(), a.raw.size() * sizeof(double)), 0) << which;
    EXPECT_EQ(std::memcmp(a.raw.data(), cached.raw.data(), a.raw.size() * sizeof(double)), 0) << which;
    EXPECT_EQ(a.status.steps, b.status.steps);
  }
}

// ---------------------------------------------------------------------------------------------
// Divergence.

TEST(CoreDivergence, AbsurdGainsStopEarlyWithFiniteSamples) {
  for (int which = 0; which < 3; ++which) {
    PaperCase c = which == 0 ? PaperCase1Gradient() : which == 1 ? PaperCase2Damped() : PaperSturn();
    c.gains.k2 = 1e9;
    c.plant.sim.dt = 0.01;
    const Series s = Record(c.plant, c.gains);
    std::printf("k2=1e9 case %d: %s after %ld steps (t=%.2f)\n", which,
                TerminationName(s.status.termination), s.status.steps, s.status.t_end);
    EXPECT_TRUE(s.status.diverged()) << which;
    EXPECT_NE(s.status.termination, Termination::kCompleted);
    EXPECT_LT(s.status.steps, c.plant.sim.Steps()) << which;
    EXPECT_EQ(static_cast<long>(s.size()), s.status.steps + 1);
    EXPECT_DOUBLE_EQ(s.status.t_end, s.t.back());
    EXPECT_TRUE(s.all_finite) << which << ": the observer saw a non-finite value";
  }
}

TEST(CoreDivergence, NanInitialStateIsNonFinite) {
  PaperCase c = PaperCase2Damped();
  c.plant.follower.position.y() = std::numeric_limits<double>::quiet_NaN();
  const Series s = Record(c.plant, c.gains);
  EXPECT_EQ(s.status.termination, Termination::kNonFinite);
  EXPECT_TRUE(s.status.diverged());
  EXPECT_EQ(s.status.steps, -1);  // no sample observed

  PaperCase d = PaperCase2Damped();
  d.plant.follower.velocity.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(Record(d.plant, d.gains).status.termination, Termination::kNonFinite);
}

// Simulate() checks the initial state before the first observer call: a non-finite initial
// state never reaches the observer (spec section 3: NaN never reaches a report), and an initial
// state outside a bound is flagged at once.
TEST(CoreDivergence, NonFiniteInitialStateIsNeverObserved) {
  PaperCase c = PaperCase2Damped();
  c.plant.follower.position.y() = std::numeric_limits<double>::quiet_NaN();
  const Series s = Record(c.plant, c.gains);
  EXPECT_EQ(s.status.termination, Termination::kNonFinite);
  EXPECT_EQ(s.status.steps, -1);
  EXPECT_TRUE(s.all_finite) << "the observer saw sample 0 with a NaN state";

  PaperCase far = PaperCase2Damped();
  far.plant.sim.max_distance = 10.0;  // |p_d(0)| = 54.77 m
  const Series f = Record(far.plant, far.gains);
  EXPECT_EQ(f.status.termination, Termination::kDistance);
  EXPECT_EQ(f.status.steps, -1);
}

TEST(CoreDivergence, DistanceAndSpeedBounds) {
  PaperCase c = PaperCase2Damped();
  c.plant.follower.velocity = Vec3(25.0, 0.0, 0.0);
  // |p_d| starts at 54.77 m and peaks at 55.66 m (t = 0.39 s) as the slower follower drops back.
  c.plant.sim.max_distance = 55.2;
  const Series s = Record(c.plant, c.gains);
  EXPECT_EQ(s.status.termination, Termination::kDistance);
  EXPECT_GT(s.status.steps, 0);
  EXPECT_LT(s.status.t_end, 0.39);
  EXPECT_TRUE(s.all_finite);

  PaperCase d = PaperCase2Damped();
  d.plant.sim.max_speed = 5.5;  // |v_f - v_l| = 5 at t = 0 and peaks at 9.37 m/s
  EXPECT_EQ(Record(d.plant, d.gains).status.termination, Termination::kSpeed);

  PaperCase e = PaperCase2Damped();
  e.plant.sim.max_internal = 12.0;  // max |xi_i| is 12.84 m/s, early in the run
  EXPECT_EQ(Record(e.plant, e.gains).status.termination, Termination::kInternal);
}

}  // namespace
}  // namespace ringtune
