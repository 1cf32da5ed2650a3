// Leader models (core/leader.h): the analytic kinematics are self-consistent and match spec
// section 1.
//
// For straight, sturn and turn leaders (and an sturn with negative amplitude and nonzero chi0, a
// turn with gamma0 != 0 and a negative rate), at many times:
//   - the central time derivative of p matches v, and that of v matches a;
//   - p(0) = params.position, |v| = speed, v = speed * R * e1;
//   - R = LeaderRotation(gamma, chi) is orthonormal with det 1, and gamma, chi follow the kind's law.
// The sturn's Bessel-series position is compared against a composite Simpson quadrature of v.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <string>
#include <vector>

#include "ringtune/core/leader.h"
#include "ringtune/core/types.h"

namespace ringtune {
namespace {

struct NamedLeader {
  std::string name;
  LeaderParams params;
};

std::vector<NamedLeader> AllLeaders() {
  std::vector<NamedLeader> out;
  LeaderParams p;  // defaults: [-300,-500,1000], 30 m/s
  p.kind = LeaderKind::kStraight;
  out.push_back({"straight", p});

  LeaderParams ps = p;
  ps.kind = LeaderKind::kStraight;
  ps.gamma0 = 0.3;
  ps.chi0 = -2.0;
  ps.speed = 45.0;
  out.push_back({"straight_climb_angle", ps});

  LeaderParams s = p;
  s.kind = LeaderKind::kSturn;
  s.amplitude = 0.6;
  s.period = 40.0;
  out.push_back({"sturn_paper", s});

  LeaderParams sn = s;
  sn.amplitude = -0.9;
  sn.chi0 = 0.7;
  sn.period = 25.0;
  sn.speed = 22.0;
  sn.position = Vec3(10.0, -40.0, 500.0);
  out.push_back({"sturn_negative_amplitude_chi0", sn});

  LeaderParams sl = s;
  sl.amplitude = 2.5;  // a large swing: many Bessel terms
  sl.chi0 = -1.2;
  sl.period = 60.0;
  out.push_back({"sturn_large_amplitude", sl});

  LeaderParams t = p;
  t.kind = LeaderKind::kTurn;
  t.turn_rate = 0.05;
  out.push_back({"turn_level", t});

  LeaderParams th = t;
  th.gamma0 = -0.2;  // climbing helix (positive gamma points e1 down)
  th.chi0 = 1.1;
  th.turn_rate = -0.12;
  th.speed = 35.0;
  out.push_back({"turn_helix_negative_rate", th});
  return out;
}

/// The kind's angle law, written from the spec independently of leader.cc.
void ExpectedAngles(const LeaderParams& lp, double t, double* gamma, double* chi) {
  switch (lp.kind) {
    case LeaderKind::kStraight:
      *gamma = lp.gamma0;
      *chi = lp.chi0;
      return;
    case LeaderKind::kSturn:
      *gamma = 0.0;
      *chi = lp.chi0 + lp.amplitude * std::sin(2.0 * M_PI * t / lp.period);
      return;
    case LeaderKind::kTurn:
      *gamma = lp.gamma0;
      *chi = lp.chi0 + lp.turn_rate * t;
      return;
  }
}

std::vector<double> SampleTimes() {
  std::vector<double> ts;
  for (int i = 0; i <= 240; ++i) ts.push_back(0.5 * i + 0.0123 * (i % 7));  // 0 .. ~120 s
  ts.push_back(1e-3);
  ts.push_back(333.3);
  return ts;
}

TEST(CoreLeader, KindNames) {
  EXPECT_STREQ(LeaderKindName(LeaderKind::kStraight), "straight");
  EXPECT_STREQ(LeaderKindName(LeaderKind::kSturn), "sturn");
  EXPECT_STREQ(LeaderKindName(LeaderKind::kTurn), "turn");
}

TEST(CoreLeader, InitialPositionIsParamsPosition) {
  for (const NamedLeader& nl : AllLeaders()) {
    const LeaderModel m(nl.params);
    const LeaderState s = m.Eval(0.0);
    EXPECT_LE((s.p - nl.params.position).norm(), 1e-12) << nl.name;
  }
}

TEST(CoreLeader, VelocityIsSpeedAlongRotatedE1) {
  for (const NamedLeader& nl : AllLeaders()) {
    const LeaderModel m(nl.params);
    const double V = nl.params.speed;
    for (double t : SampleTimes()) {
      const LeaderState s = m.Eval(t);
      double gamma = 0.0, chi = 0.0;
      ExpectedAngles(nl.params, t, &gamma, &chi);
      ASSERT_NEAR(s.gamma, gamma, 1e-12) << nl.name << " t=" << t;
      ASSERT_NEAR(s.chi, chi, 1e-12) << nl.name << " t=" << t;
      ASSERT_LE((s.R - LeaderRotation(gamma, chi)).cwiseAbs().maxCoeff(), 1e-12)
          << nl.name << " t=" << t;
      // R orthonormal, det 1.
      ASSERT_LE((s.R.transpose() * s.R - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-14)
          << nl.name << " t=" << t;
      ASSERT_NEAR(s.R.determinant(), 1.0, 1e-14) << nl.name << " t=" << t;
      // v = V R e1 and |v| = V.
      ASSERT_LE((s.v - V * s.R * Vec3::UnitX()).norm(), 1e-12 * V) << nl.name << " t=" << t;
      ASSERT_NEAR(s.v.norm(), V, 1e-12 * V) << nl.name << " t=" << t;
    }
  }
}

TEST(CoreLeader, RotationMatchesPaperEquation6) {
  // (6): Rz(chi) * Ry(gamma) with Ry = [[cg,0,sg],[0,1,0],[-sg,0,cg]].
  for (double gamma : {-1.2, -0.3, 0.0, 0.4, 1.5}) {
    for (double chi : {-3.0, -0.5, 0.0, 0.9, 2.7}) {
      Mat3 rz, ry;
      rz << std::cos(chi), -std::sin(chi), 0, std::sin(chi), std::cos(chi), 0, 0, 0, 1;
      ry << std::cos(gamma), 0, std::sin(gamma), 0, 1, 0, -std::sin(gamma), 0, std::cos(gamma);
      EXPECT_LE((LeaderRotation(gamma, chi) - rz * ry).cwiseAbs().maxCoeff(), 1e-15);
    }
  }
  // A positive gamma points e1 down (the header's note): v_z = -V sin(gamma).
  EXPECT_LT(LeaderRotation(0.3, 0.0)(2, 0), 0.0);
}

TEST(CoreLeader, PositionDerivativeIsVelocity) {
  const double h = 1e-3;
  for (const NamedLeader& nl : AllLeaders()) {
    const LeaderModel m(nl.params);
    const double V = nl.params.speed;
    for (double t : SampleTimes()) {
      const LeaderState s = m.Eval(t);
      const Vec3 fd = (m.Eval(t + h).p - m.Eval(t - h).p) / (2.0 * h);
      // Truncation h^2/6 |p'''| ~ 1e-7 V chidot^2; round-off eps |p| / h ~ 1e-9.
      ASSERT_LE((fd - s.v).norm(), 1e-6 * V) << nl.name << " t=" << t << "\nfd " << fd.transpose()
                                             << "\nv  " << s.v.transpose();
    }
  }
}

TEST(CoreLeader, VelocityDerivativeIsAcceleration) {
  const double h = 1e-3;
  for (const NamedLeader& nl : AllLeaders()) {
    const LeaderModel m(nl.params);
    const double V = nl.params.speed;
    double max_a = 0.0;
    for (double t : SampleTimes()) {
      const LeaderState s = m.Eval(t);
      max_a = std::max(max_a, s.a.norm());
      const Vec3 fd = (m.Eval(t + h).v - m.Eval(t - h).v) / (2.0 * h);
      ASSERT_LE((fd - s.a).norm(), 1e-6 * (s.a.norm() + 1e-3 * V))
          << nl.name << " t=" << t << "\nfd " << fd.transpose() << "\na  " << s.a.transpose();
      // a is horizontal for all three kinds (gamma constant).
      ASSERT_EQ(s.a.z(), 0.0) << nl.name;
    }
    if (nl.params.kind == LeaderKind::kStraight) {
      EXPECT_EQ(max_a, 0.0) << nl.name;
    } else {
      EXPECT_GT(max_a, 0.1) << nl.name;  // not vacuous
    }
  }
}

TEST(CoreLeader, TurnIsACircleOrHelix) {
  for (const NamedLeader& nl : AllLeaders()) {
    if (nl.params.kind != LeaderKind::kTurn) continue;
    const LeaderParams& lp = nl.params;
    const LeaderModel m(lp);
    const double w = lp.turn_rate;
    const double vh = lp.speed * std::cos(lp.gamma0);
    // The horizontal centre: p0 + (vh / w) * (-sin chi0, cos chi0); radius vh / |w|.
    const Vec3 c = lp.position + (vh / w) * Vec3(-std::sin(lp.chi0), std::cos(lp.chi0), 0.0);
    for (double t : SampleTimes()) {
      const LeaderState s = m.Eval(t);
      const Vec3 d = s.p - c;
      ASSERT_NEAR(std::hypot(d.x(), d.y()), vh / std::fabs(w), 1e-9 * vh / std::fabs(w))
          << nl.name << " t=" << t;
      ASSERT_NEAR(s.p.z(), lp.position.z() - lp.speed * std::sin(lp.gamma0) * t, 1e-9)
          << nl.name << " t=" << t;
      // Centripetal: |a| = vh |w|, pointing to the axis.
      ASSERT_NEAR(s.a.norm(), vh * std::fabs(w), 1e-12);
      ASSERT_NEAR(s.a.dot(Vec3(-d.x(), -d.y(), 0.0).normalized()), vh * std::fabs(w), 1e-9);
    }
  }
}

TEST(CoreLeader, SturnPositionMatchesSimpsonQuadrature) {
  // p(t) = p0 + int_0^t v, with v taken from the spec's law directly (not from leader.cc):
  // v = V (cos chi, sin chi, 0), chi = chi0 + A sin(2 pi t / P). Composite Simpson with 1e5
  // intervals on [0, T] (error ~ h^4 T V chidot^4 / 180 ~ 1e-12 m) and Kahan summation.
  for (const NamedLeader& nl : AllLeaders()) {
    if (nl.params.kind != LeaderKind::kSturn) continue;
    const LeaderParams& lp = nl.params;
    const LeaderModel m(lp);
    auto vel = [&](double t) {
      const double chi = lp.chi0 + lp.amplitude * std::sin(2.0 * M_PI * t / lp.period);
      return Vec3(lp.speed * std::cos(chi), lp.speed * std::sin(chi), 0.0);
    };
    for (double T : {7.3, 33.0, 60.0, 120.0}) {
      const int n = 100000;
      const double h = T / n;
      Vec3 sum = Vec3::Zero(), comp = Vec3::Zero();
      auto add = [&](const Vec3& term) {
        const Vec3 y = term - comp;
        const Vec3 s = sum + y;
        comp = (s - sum) - y;
        sum = s;
      };
      add(vel(0.0));
      add(vel(T));
      for (int i = 1; i < n; ++i) add(((i % 2 == 1) ? 4.0 : 2.0) * vel(i * h));
      const Vec3 quad = lp.position + (h / 3.0) * sum;
      const Vec3 p = m.Eval(T).p;
      EXPECT_LE((p - quad).norm(), 1e-7) << nl.name << " T=" << T << "\nseries " << p.transpose()
                                         << "\nquad   " << quad.transpose();
      EXPECT_EQ(p.z(), lp.position.z()) << nl.name;  // fixed altitude
    }
  }
}

TEST(CoreLeader, SturnIsPeriodicDrift) {
  // Over one period the sturn advances by V J0(A) P along chi0 (the Jacobi-Anger mean): the
  // displacement over [t, t + P] does not depend on t.
  for (const NamedLeader& nl : AllLeaders()) {
    if (nl.params.kind != LeaderKind::kSturn) continue;
    const LeaderParams& lp = nl.params;
    const LeaderModel m(lp);
    const double P = lp.period;
    const Vec3 drift = lp.speed * std::cyl_bessel_j(0.0, std::fabs(lp.amplitude)) * P *
                       Vec3(std::cos(lp.chi0), std::sin(lp.chi0), 0.0);
    for (double t : {0.0, 3.7, 19.0, 55.5}) {
      EXPECT_LE((m.Eval(t + P).p - m.Eval(t).p - drift).norm(), 1e-9) << nl.name << " t=" << t;
    }
  }
}

TEST(CoreLeader, EvalIsPureAndDeterministic) {
  for (const NamedLeader& nl : AllLeaders()) {
    const LeaderModel m(nl.params);
    const LeaderModel copy = m;
    for (double t : {0.0, 1.25, 97.0}) {
      const LeaderState a = m.Eval(t), b = m.Eval(t), c = copy.Eval(t);
      EXPECT_EQ(a.p, b.p);
      EXPECT_EQ(a.v, b.v);
      EXPECT_EQ(a.a, b.a);
      EXPECT_EQ(a.R, b.R);
      EXPECT_EQ(a.p, c.p);
    }
  }
}

}  // namespace
}  // namespace ringtune
