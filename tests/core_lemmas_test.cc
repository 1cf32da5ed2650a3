// The paper's lemmas and the reference velocity's algebra, at random points.
//
// Each test draws configurations from a fixed-seed std::mt19937: a relative position p_d, a leader
// rotation R from random (gamma, chi), random mu1 > 0 and mu2 >= 0 (some exactly 0), a random
// ring (centre, radius) and both ring frames. It then checks, with the functions of core/ring.h:
//   Lemma 3   M = mu1 I + mu2 J^T J is positive definite;
//   Lemma 4   H M^-1 is symmetric positive semidefinite;
//   (26)      the damping term lies in the half-space opposite the gradient step;
//   (13)      V1 = f^T f / 2 does not increase along dp_d/dt = v_ref (analytically, with the true
//             df/dp_d = 2 J, and by a finite difference along p_d += h v_ref);
//   (10)      2 J equals a finite-difference Jacobian of f;
//   (11)      ReferenceVelocity's closed form equals a general symmetric solve, and its norm cap
//             clips to exactly vref_max.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "ringtune/core/model.h"
#include "ringtune/core/ring.h"
#include "ringtune/core/types.h"
#include "tests/core_scalar.h"

namespace ringtune {
namespace {

constexpr int kTrials = 4000;

/// One random point of the lemmas' domain.
struct LemmaPoint {
  RingParams ring;
  Mat3 R = Mat3::Identity();
  Vec3 p_d = Vec3::Zero();
  double mu1 = 1.0;
  double mu2 = 0.0;
};

class PointSource {
 public:
  explicit PointSource(unsigned seed) : rng_(seed) {}

  LemmaPoint Next(RingFrame frame) {
    LemmaPoint pt;
    pt.ring.frame = frame;
    pt.ring.radius = Uniform(0.5, 30.0);
    pt.ring.center = Vec3(Uniform(-20, 20), Uniform(-20, 20), Uniform(-20, 20));
    const double gamma = Uniform(-1.4, 1.4);
    const double chi = Uniform(-M_PI, M_PI);
    pt.R = LeaderRotation(gamma, chi);
    // Positions at several scales, so that both the far field and the ring's neighbourhood
    // (where f is small and M is close to mu1 I) are visited.
    const double scale = std::pow(10.0, Uniform(-1.0, 2.0));
    pt.p_d = Vec3(Uniform(-1, 1), Uniform(-1, 1), Uniform(-1, 1)) * scale;
    pt.mu1 = std::pow(10.0, Uniform(-1.0, 1.5));
    const double u = Uniform(0.0, 1.0);
    pt.mu2 = u < 0.2 ? 0.0 : std::pow(10.0, Uniform(-2.0, 1.0));
    return pt;
  }

  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }

 private:
  std::mt19937 rng_;
};

const RingFrame kFrames[] = {RingFrame::kInertial, RingFrame::kLeader};

const char* FrameName(RingFrame f) { return f == RingFrame::kInertial ? "inertial" : "leader"; }

Vec2 F(const RingResidual& r) { return Vec2(r.f1, r.f2); }

/// M = mu1 I + mu2 J^T J.
Mat3 MatrixM(const LemmaPoint& pt, const Mat23& J) {
  return pt.mu1 * Mat3::Identity() + pt.mu2 * J.transpose() * J;
}

TEST(CoreLemmas, Lemma3MIsPositiveDefinite) {
  for (RingFrame frame : kFrames) {
    PointSource src(1001);
    for (int i = 0; i < kTrials; ++i) {
      const LemmaPoint pt = src.Next(frame);
      const RingResidual r = EvalRing(pt.ring, pt.R, pt.p_d);
      const Mat23 J = RingJacobian(pt.ring, pt.R, r);
      const Mat3 M = MatrixM(pt, J);
      Eigen::SelfAdjointEigenSolver<Mat3> es(M);
      ASSERT_EQ(es.info(), Eigen::Success);
      const double lmin = es.eigenvalues().minCoeff();
      const double lmax = es.eigenvalues().maxCoeff();
      ASSERT_GT(lmin, 0.0) << FrameName(frame) << " trial " << i;
      // rank H <= 2 in R^3, so the smallest eigenvalue of M is exactly mu1 (Lemma 2).
      ASSERT_NEAR(lmin, pt.mu1, 1e-12 * lmax + 1e-14) << FrameName(frame) << " trial " << i;
      // And every eigenvalue is mu1 + mu2 * lambda_i(H) >= mu1.
      Eigen::SelfAdjointEigenSolver<Mat3> eh(J.transpose() * J);
      for (int k = 0; k < 3; ++k) {
        ASSERT_NEAR(es.eigenvalues()[k], pt.mu1 + pt.mu2 * eh.eigenvalues()[k], 1e-12 * lmax)
            << FrameName(frame) << " trial " << i;
      }
    }
  }
}

TEST(CoreLemmas, Lemma4HMinvIsSymmetricPositiveSemidefinite) {
  for (RingFrame frame : kFrames) {
    PointSource src(2002);
    for (int i = 0; i < kTrials; ++i) {
      const LemmaPoint pt = src.Next(frame);
      const RingResidual r = EvalRing(pt.ring, pt.R, pt.p_d);
      const Mat23 J = RingJacobian(pt.ring, pt.R, r);
      const Mat3 H = J.transpose() * J;
      const Mat3 M = MatrixM(pt, J);
      const Mat3 Minv = M.ldlt().solve(Mat3::Identity());
      const Mat3 HMinv = H * Minv;
      // Round-off scale of the product H * M^-1.
      const double scale = std::max(H.norm() * Minv.norm(), 1e-300);
      // Symmetric (to round-off).
      ASSERT_LE((HMinv - HMinv.transpose()).norm(), 1e-12 * scale + 1e-15)
          << FrameName(frame) << " trial " << i;
      const Mat3 sym = 0.5 * (HMinv + HMinv.transpose());
      Eigen::SelfAdjointEigenSolver<Mat3> es(sym);
      ASSERT_GE(es.eigenvalues().minCoeff(), -1e-12 * scale - 1e-15)
          << FrameName(frame) << " trial " << i;
      // The eigenvalues are lambda_i(H) / (mu1 + mu2 lambda_i(H)) (25): each < 1/mu2.
      if (pt.mu2 > 0.0) {
        ASSERT_LE(es.eigenvalues().maxCoeff(), (1.0 + 1e-12) / pt.mu2);
        // (24): H M^-1 = I/mu2 - (mu1/mu2) M^-1.
        const Mat3 rhs = Mat3::Identity() / pt.mu2 -
                         (pt.mu1 / pt.mu2) * M.ldlt().solve(Mat3::Identity());
        ASSERT_LE((HMinv - rhs).norm(), 1e-9 * (1.0 / pt.mu2 + scale))
            << FrameName(frame) << " trial " << i;
      }
    }
  }
}

TEST(CoreLemmas, DampingTermOpposesGradientStep26) {
  int strictly_negative = 0;
  for (RingFrame frame : kFrames) {
    PointSource src(3003);
    for (int i = 0; i < kTrials; ++i) {
      const LemmaPoint pt = src.Next(frame);
      const RingResidual r = EvalRing(pt.ring, pt.R, pt.p_d);
      const Mat23 J = RingJacobian(pt.ring, pt.R, r);
      const Mat3 H = J.transpose() * J;
      const Mat3 M = MatrixM(pt, J);
      const Vec3 g = J.transpose() * F(r);
      const Vec3 gradient_step = -(1.0 / pt.mu1) * g;
      const Vec3 damping = (pt.mu2 / pt.mu1) * (H * M.ldlt().solve(g));
      const double p = gradient_step.dot(damping);
      const double scale = gradient_step.norm() * damping.norm();
      ASSERT_LE(p, 1e-12 * scale) << FrameName(frame) << " trial " << i;
      if (p < 0.0) ++strictly_negative;
      // (23): the sum of the two terms is v_ref of (11).
      const Vec3 v = ReferenceVelocity(pt.ring, pt.R, r, pt.mu1, pt.mu2, kInf);
      ASSERT_LE((gradient_step + damping - v).norm(),
                1e-9 * (gradient_step.norm() + damping.norm()) + 1e-300)
          << FrameName(frame) << " trial " << i;
    }
  }
  // Not vacuous: most draws have mu2 > 0 and a nonzero residual.
  EXPECT_GT(strictly_negative, kTrials);
}

TEST(CoreLemmas, V1DecreasesAlongReferenceVelocity13) {
  for (RingFrame frame : kFrames) {
    PointSource src(4004);
    for (int i = 0; i < kTrials; ++i) {
      const LemmaPoint pt = src.Next(frame);
      // Half the draws with an active cap: the cap rescales v_ref and must keep dV1/dt <= 0.
      const double cap = (i % 2 == 0) ? kInf : src.Uniform(0.1, 20.0);
      const RingResidual r = EvalRing(pt.ring, pt.R, pt.p_d);
      const Mat23 J = RingJacobian(pt.ring, pt.R, r);
      const Vec2 f = F(r);
      const Vec3 grad_v1 = 2.0 * J.transpose() * f;  // dV1/dp_d with the true df/dp_d = 2 J
      const Vec3 v = ReferenceVelocity(pt.ring, pt.R, r, pt.mu1, pt.mu2, cap);
      const double dv1 = grad_v1.dot(v);
      const double bound = grad_v1.norm() * v.norm();  // |dV1/dt| <= this
      ASSERT_LE(dv1, 1e-14 * bound) << FrameName(frame) << " trial " << i;
      if (cap == kInf) {
        // (13) exactly: dV1/dt = -2 (J^T f)^T M^-1 (J^T f).
        const Vec3 g = J.transpose() * f;
        const double expected = -2.0 * g.dot(MatrixM(pt, J).llt().solve(g));
        ASSERT_NEAR(dv1, expected, 1e-10 * bound + 1e-300) << FrameName(frame) << " trial " << i;
      }
      // Finite difference in time of V1 along p_d(t) = p_d + t v_ref, the leader frozen.
      if (v.norm() == 0.0) continue;
      const double length = pt.p_d.norm() + pt.ring.center.norm() + pt.ring.radius;
      const double h = 1e-3 * length / v.norm();  // a step of 1e-3 of the geometry's size
      auto v1 = [&](double tau) {
        const RingResidual rr = EvalRing(pt.ring, pt.R, pt.p_d + tau * v);
        return 0.5 * (rr.f1 * rr.f1 + rr.f2 * rr.f2);
      };
      // f is quadratic along the line, so V1(tau) is a quartic: the central difference's error
      // is exactly (h^2 / 6) V1''' and one Richardson step removes it, leaving round-off only.
      const double d_h = (v1(h) - v1(-h)) / (2.0 * h);
      const double d_h2 = (v1(0.5 * h) - v1(-0.5 * h)) / h;
      const double fd = (4.0 * d_h2 - d_h) / 3.0;
      const double v1_0 = v1(0.0);
      const double tol = 1e-12 * bound + 1e-14 * v1_0 / h;
      ASSERT_NEAR(fd, dv1, tol) << FrameName(frame) << " trial " << i;
      ASSERT_LE(fd, tol) << FrameName(frame) << " trial " << i;
      // And the step really decreases V1 whenever the decrease is above round-off.
      if (-dv1 * h > 1e-10 * v1_0) {
        ASSERT_LT(v1(h), v1_0) << FrameName(frame) << " trial " << i;
      }
    }
  }
}

TEST(CoreLemmas, TwiceJMatchesFiniteDifferenceJacobian10) {
  for (RingFrame frame : kFrames) {
    PointSource src(5005);
    for (int i = 0; i < kTrials; ++i) {
      const LemmaPoint pt = src.Next(frame);
      const RingResidual r = EvalRing(pt.ring, pt.R, pt.p_d);
      const Mat23 J = RingJacobian(pt.ring, pt.R, r);
      const double h = 1e-3;
      Mat23 fd;
      for (int j = 0; j < 3; ++j) {
        const Vec3 e = Vec3::Unit(j) * h;
        const RingResidual rp = EvalRing(pt.ring, pt.R, pt.p_d + e);
        const RingResidual rm = EvalRing(pt.ring, pt.R, pt.p_d - e);
        fd.col(j) = (F(rp) - F(rm)) / (2.0 * h);
      }
      // f is quadratic in p_d, so the central difference is exact up to round-off.
      const double fmax = F(r).cwiseAbs().maxCoeff() + r.q.squaredNorm() + pt.ring.radius * pt.ring.radius;
      const double tol = 1e-14 * fmax / h + 1e-12 * (2.0 * J).cwiseAbs().maxCoeff();
      ASSERT_LE((fd - 2.0 * J).cwiseAbs().maxCoeff(), tol)
          << FrameName(frame) << " trial " << i << "\nfd=\n" << fd << "\n2J=\n" << 2.0 * J;
      if (frame == RingFrame::kLeader) {
        Mat23 jq;
        jq << r.q.x(), 0, 0, 0, r.q.y(), r.q.z();
        ASSERT_LE((J - jq * pt.R.transpose()).cwiseAbs().maxCoeff(),
                  1e-15 * (jq.cwiseAbs().maxCoeff() + 1.0));
      }
    }
  }
}

TEST(CoreLemmas, ReferenceVelocityEqualsGeneralSolve11) {
  double worst_llt = 0.0, worst_ldlt = 0.0, worst_ext = 0.0;
  for (RingFrame frame : kFrames) {
    PointSource src(6006);
    for (int i = 0; i < kTrials; ++i) {
      const LemmaPoint pt = src.Next(frame);
      const RingResidual r = EvalRing(pt.ring, pt.R, pt.p_d);
      const Mat23 J = RingJacobian(pt.ring, pt.R, r);
      const Mat3 M = MatrixM(pt, J);
      const Vec3 g = J.transpose() * F(r);
      const Vec3 v = ReferenceVelocity(pt.ring, pt.R, r, pt.mu1, pt.mu2, kInf);
      const Vec3 v_llt = -M.llt().solve(g);
      const Vec3 v_ldlt = -M.ldlt().solve(g);
      const double n = std::max(v_llt.norm(), 1e-300);
      // The general solve's forward error grows with cond(M) = (mu1 + mu2 lambda_max(H)) / mu1;
      // the closed form does not lose accuracy there, so the tolerance is the solve's.
      Eigen::SelfAdjointEigenSolver<Mat3> es(M);
      const double cond = es.eigenvalues().maxCoeff() / es.eigenvalues().minCoeff();
      const double tol = 1e-12 + 8.0 * std::numeric_limits<double>::epsilon() * cond;
      worst_llt = std::max(worst_llt, (v - v_llt).norm() / n / tol);
      worst_ldlt = std::max(worst_ldlt, (v - v_ldlt).norm() / n / tol);
      ASSERT_LE((v - v_llt).norm(), tol * n) << FrameName(frame) << " trial " << i << " cond " << cond;
      ASSERT_LE((v - v_ldlt).norm(), tol * n) << FrameName(frame) << " trial " << i << " cond " << cond;
      // Against an extended-precision solve the closed form is accurate to ~1e-13 whatever
      // cond(M) (long double's own error is cond * 1e-19 < 1e-12 here).
      using Mat3L = Eigen::Matrix<long double, 3, 3>;
      using Vec3L = Eigen::Matrix<long double, 3, 1>;
      const Mat3L ML = pt.mu1 * Mat3L::Identity() +
                       static_cast<long double>(pt.mu2) * J.cast<long double>().transpose() *
                           J.cast<long double>();
      const Vec3L gL = J.cast<long double>().transpose() *
                       Eigen::Matrix<long double, 2, 1>(r.f1, r.f2);
      const Vec3 v_ext = (-ML.llt().solve(gL)).cast<double>();
      worst_ext = std::max(worst_ext, (v - v_ext).norm() / n);
      ASSERT_LE((v - v_ext).norm(), 1e-12 * n) << FrameName(frame) << " trial " << i << " cond " << cond;
      // The system's residual: M v = -J^T f.
      ASSERT_LE((M * v + g).norm(), 1e-12 * (M.norm() * v.norm() + g.norm()) + 1e-300);
    }
  }
  RecordProperty("worst_rel_llt", std::to_string(worst_llt));
  RecordProperty("worst_rel_ldlt", std::to_string(worst_ldlt));
  RecordProperty("worst_rel_extended", std::to_string(worst_ext));
  std::printf("closed form vs solve: worst |dv|/|v|/tol llt %.3g, ldlt %.3g; vs long double %.3g\n",
              worst_llt, worst_ldlt, worst_ext);
}

TEST(CoreLemmas, ReferenceVelocityNormCap) {
  int clipped = 0, inactive = 0;
  for (RingFrame frame : kFrames) {
    PointSource src(7007);
    for (int i = 0; i < kTrials; ++i) {
      const LemmaPoint pt = src.Next(frame);
      const RingResidual r = EvalRing(pt.ring, pt.R, pt.p_d);
      const Vec3 v = ReferenceVelocity(pt.ring, pt.R, r, pt.mu1, pt.mu2, kInf);
      const double n = v.norm();
      if (!(n > 0.0)) continue;
      // Active: the cap clips to exactly vref_max, keeping the direction.
      const double cap = n * src.Uniform(0.01, 0.99);
      const Vec3 vc = ReferenceVelocity(pt.ring, pt.R, r, pt.mu1, pt.mu2, cap);
      ASSERT_NEAR(vc.norm(), cap, 4e-16 * cap) << FrameName(frame) << " trial " << i;
      ASSERT_LE((vc - v * (cap / n)).norm(), 1e-15 * cap) << FrameName(frame) << " trial " << i;
      ++clipped;
      // Inactive: a cap above |v_ref| (or equal to it) changes nothing, bit for bit.
      const double loose = n * src.Uniform(1.0 + 1e-9, 10.0);
      const Vec3 vl = ReferenceVelocity(pt.ring, pt.R, r, pt.mu1, pt.mu2, loose);
      ASSERT_EQ(vl, v) << FrameName(frame) << " trial " << i;
      ++inactive;
    }
  }
  EXPECT_GT(clipped, kTrials);
  EXPECT_GT(inactive, kTrials);
}

TEST(CoreLemmas, ReferenceVelocityPaperInitialPoint) {
  // Hand-computed for the paper's initial condition: p_d = [-50,-20,10], R = I, c^L = [-10,0,0]:
  // q = [-40,-20,10], f1 = 1600, f2 = 400, mu1 = 10, mu2 = 2:
  //   v_x = 40 * 1600 / (10 + 2 * 1600),  v_yz = -(-20, 10) * 400 / (10 + 2 * 500).
  RingParams ring;
  const RingResidual r = EvalRing(ring, Mat3::Identity(), Vec3(-50, -20, 10));
  EXPECT_DOUBLE_EQ(r.f1, 1600.0);
  EXPECT_DOUBLE_EQ(r.f2, 400.0);
  const Vec3 v = ReferenceVelocity(ring, Mat3::Identity(), r, 10.0, 2.0, kInf);
  EXPECT_NEAR(v.x(), 40.0 * 1600.0 / 3210.0, 1e-12);
  EXPECT_NEAR(v.y(), 20.0 * 400.0 / 1010.0, 1e-12);
  EXPECT_NEAR(v.z(), -10.0 * 400.0 / 1010.0, 1e-12);
  // Gradient case, capped at 20 m/s: -J^T f / mu1 = (6400, 800, -400) -> clipped.
  const Vec3 vg = ReferenceVelocity(ring, Mat3::Identity(), r, 10.0, 0.0, 20.0);
  const Vec3 dir = Vec3(6400.0, 800.0, -400.0).normalized();
  EXPECT_LE((vg - 20.0 * dir).norm(), 1e-12);
}

TEST(CoreLemmas, RingErrorIsDistanceToRing) {
  PointSource src(8008);
  for (int i = 0; i < kTrials; ++i) {
    RingParams ring;
    ring.radius = src.Uniform(0.5, 30.0);
    const Vec3 q(src.Uniform(-50, 50), src.Uniform(-50, 50), src.Uniform(-50, 50));
    // Brute force: minimum over points of the ring (0, Rr cos th, Rr sin th), refined.
    const double th0 = std::atan2(q.z(), q.y());
    const Vec3 nearest(0.0, ring.radius * std::cos(th0), ring.radius * std::sin(th0));
    double best = (q - nearest).norm();
    for (int k = 0; k < 64; ++k) {
      const double th = 2.0 * M_PI * k / 64.0;
      best = std::min(best, (q - Vec3(0.0, ring.radius * std::cos(th), ring.radius * std::sin(th))).norm());
    }
    ASSERT_NEAR(RingError(ring, q), best, 1e-9 * (1.0 + best));
  }
}

}  // namespace
}  // namespace ringtune
