// The paper cases on the closed loop and its RK4 simulator (core/model.h, core/simulate.h):
//   - their configurations, initial state and the spec's check values for paper_case2_damped;
//   - the paper's claims (spec section 2) on the simulated series of the three paper cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "ringtune/core/model.h"
#include "ringtune/core/simulate.h"
#include "tests/core_paper_cases.h"
#include "tests/core_series.h"

namespace ringtune {
namespace {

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

}  // namespace
}  // namespace ringtune
