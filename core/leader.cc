#include "ringtune/core/leader.h"

#include <cmath>

#include "core/kernel_exogenous.h"
#include "core/lane_setup.h"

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

Mat3 LeaderRotation(double gamma, double chi) {
  double cg, sg, cc, sc, r[9];
  lane::SinCos(gamma, &sg, &cg);
  lane::SinCos(chi, &sc, &cc);
  lane::Rotation<double>(cg, sg, cc, sc, r);
  return internal::ToMat3(r);
}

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
  // The kernel's leader (core/kernel_exogenous.h) at width 1.
  LaneScenario lane;
  internal::FillLaneLeader(*this, &lane);
  const LaneScenario* ptr = &lane;
  lane::LaneConst<double> c{};
  lane::BuildConst<double>(&ptr, 1, &c);
  lane::LeaderLanes<double> L;
  lane::EvalLeader<double>(c, t, &L);
  LeaderState s;
  s.p = internal::ToVec3(L.p), s.v = internal::ToVec3(L.v), s.a = internal::ToVec3(L.a);
  s.R = internal::ToMat3(L.R);
  s.gamma = params_.kind == LeaderKind::kSturn ? 0.0 : params_.gamma0;
  s.chi = L.chi;
  s.omega = Vec3(0.0, 0.0, L.wz);
  return s;
}

}  // namespace ringtune
