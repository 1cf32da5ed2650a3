#include "ringtune/core/leader.h"

#include <cmath>

namespace ringtune {

const char* LeaderKindName(LeaderKind kind) {
  switch (kind) {
    case LeaderKind::kStraight:
      return "straight";
    case LeaderKind::kSturn:
      return "sturn";
    case LeaderKind::kTurn:
      return "turn";
  }
  return "?";
}

namespace {

/// LeaderRotation(gamma, chi) from the sines and cosines, element for element the same
/// arithmetic (so the result is bit-identical).
Mat3 RotationFrom(double cg, double sg, double cc, double sc) {
  Mat3 r;
  r << cc * cg, -sc, cc * sg,  //
      sc * cg, cc, sc * sg,    //
      -sg, 0.0, cg;
  return r;
}

}  // namespace

LeaderModel::LeaderModel(const LeaderParams& params) : params_(params) {
  cos_gamma0_ = lane::Cos(params_.gamma0);
  sin_gamma0_ = lane::Sin(params_.gamma0);
  cos_chi0_ = lane::Cos(params_.chi0);
  sin_chi0_ = lane::Sin(params_.chi0);
  rotation0_ = LeaderRotation(params_.gamma0, params_.chi0);
  velocity0_ = params_.speed * rotation0_.col(0);
  if (params_.kind != LeaderKind::kSturn) return;
  const double a = params_.amplitude;
  terms_ = 1;
  for (int n = 0; n < kMaxTerms; ++n) {
    bessel_[n] = std::cyl_bessel_j(static_cast<double>(n), std::fabs(a));
    // J_n(-A) = (-1)^n J_n(A).
    if (a < 0.0 && (n % 2 == 1)) bessel_[n] = -bessel_[n];
    if (n > std::fabs(a) + 2.0 && std::fabs(bessel_[n]) < 1e-18) break;
    terms_ = n + 1;
  }
  const double w = 2.0 * M_PI / params_.period;
  for (int n = 1; n < terms_; ++n) series_[n] = 2.0 * bessel_[n] / (n * w);
}

bool LeaderModel::Rotates() const {
  switch (params_.kind) {
    case LeaderKind::kStraight:
      return false;
    case LeaderKind::kTurn:
      return params_.turn_rate != 0.0;
    case LeaderKind::kSturn:
      return params_.amplitude != 0.0;
  }
  return true;
}

LeaderState LeaderModel::Eval(double t) const {
  const LeaderParams& lp = params_;
  LeaderState s;
  switch (lp.kind) {
    case LeaderKind::kStraight: {
      s.gamma = lp.gamma0;
      s.chi = lp.chi0;
      s.R = rotation0_;
      s.v = velocity0_;
      s.p = lp.position + s.v * t;
      s.a.setZero();
      break;
    }
    case LeaderKind::kTurn: {
      const double w = lp.turn_rate;
      s.gamma = lp.gamma0;
      s.chi = lp.chi0 + w * t;
      const double cc = lane::Cos(s.chi), sc = lane::Sin(s.chi);
      s.R = RotationFrom(cos_gamma0_, sin_gamma0_, cc, sc);
      s.v = lp.speed * s.R.col(0);
      const double vh = lp.speed * cos_gamma0_;  // horizontal speed
      if (std::fabs(w) * (t > 1.0 ? t : 1.0) < 1e-9) {
        // Degenerate rate: the circle is a line to machine precision.
        s.p = lp.position + s.v * t;
      } else {
        // sin(a+wt) - sin(a) = 2 cos(a + wt/2) sin(wt/2), cos(a) - cos(a+wt) = 2 sin(a + wt/2)
        // sin(wt/2): no cancellation at small rates.
        const double mid = lp.chi0 + 0.5 * w * t;
        const double chord = 2.0 * lane::Sin(0.5 * w * t) / w;
        s.p = lp.position + Vec3(vh * lane::Cos(mid) * chord, vh * lane::Sin(mid) * chord,
                                 s.v.z() * t);
      }
      s.a = Vec3(-vh * w * sc, vh * w * cc, 0.0);
      s.omega = Vec3(0.0, 0.0, w);
      break;
    }
    case LeaderKind::kSturn: {
      const double w = 2.0 * M_PI / lp.period;
      const double th = w * t;
      s.gamma = 0.0;
      s.chi = lp.chi0 + lp.amplitude * lane::Sin(th);
      const double chidot = lp.amplitude * w * lane::Cos(th);
      const double cc = lane::Cos(s.chi), sc = lane::Sin(s.chi);
      s.R = RotationFrom(1.0, 0.0, cc, sc);  // LeaderRotation(0, chi)
      s.v = Vec3(lp.speed * cc, lp.speed * sc, 0.0);
      s.a = Vec3(-lp.speed * sc * chidot, lp.speed * cc * chidot, 0.0);
      s.omega = Vec3(0.0, 0.0, chidot);
      // C(t) = int_0^t cos(A sin w tau) dtau, S(t) = int_0^t sin(A sin w tau) dtau.
      double c_int = bessel_[0] * t;
      double s_int = 0.0;
      // sin(n th), cos(n th) by the Chebyshev recurrence.
      const double c1 = lane::Cos(th), s1 = lane::Sin(th);
      double cn = c1, sn = s1;  // n = 1
      for (int n = 1; n < terms_; ++n) {
        if (n % 2 == 0) {
          c_int += series_[n] * sn;
        } else {
          s_int += series_[n] * (1.0 - cn);
        }
        const double cn1 = cn * c1 - sn * s1;
        const double sn1 = sn * c1 + cn * s1;
        cn = cn1;
        sn = sn1;
      }
      const double cc0 = cos_chi0_, sc0 = sin_chi0_;
      // cos(chi0 + x) = cc0 cos x - sc0 sin x; sin(chi0 + x) = sc0 cos x + cc0 sin x.
      s.p = lp.position + lp.speed * Vec3(cc0 * c_int - sc0 * s_int, sc0 * c_int + cc0 * s_int, 0.0);
      break;
    }
  }
  return s;
}

}  // namespace ringtune
