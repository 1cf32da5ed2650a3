// ring.h's functions: the kernel's equations (core/kernel_model.h) at width 1.
#include "ringtune/core/ring.h"

#include <limits>

#include "core/kernel_model.h"
#include "core/lane_setup.h"

namespace ringtune {

using internal::ToArray;
using internal::ToVec3;

RingResidual EvalRing(const RingParams& ring, const Mat3& R, const Vec3& p_d) {
  double r9[9], pd[3], center[3], q[3];
  ToArray(R, r9);
  ToArray(p_d, pd);
  ToArray(ring.center, center);
  if (ring.frame == RingFrame::kInertial) {
    double rc[3];
    for (int i = 0; i < 3; ++i) rc[i] = lane::RotatedCentre<double>(r9, center, i);
    lane::RingOffsetInertial<double>(pd, rc, q);
  } else {
    lane::RingOffsetLeader<double>(r9, pd, center, q);
  }
  RingResidual r;
  r.q = ToVec3(q);
  lane::RingResiduals<double>(q, ring.radius * ring.radius, &r.f1, &r.f2);
  return r;
}

Mat23 RingJacobian(const RingParams& ring, const Mat3& R, const RingResidual& r) {
  Mat23 jq;
  jq << r.q.x(), 0.0, 0.0,  //
      0.0, r.q.y(), r.q.z();
  if (ring.frame == RingFrame::kInertial) return jq;
  return jq * R.transpose();
}

double RingError(const RingParams& ring, const Vec3& q) {
  double qa[3], radial, e;
  ToArray(q, qa);
  lane::RingChannels<double>(qa, ring.radius, &radial, &e);
  return e;
}

Vec3 ReferenceVelocity(const RingParams& ring, const Mat3& R, const RingResidual& r, double mu1,
                       double mu2, double vref_max) {
  double q[3], v[3];
  ToArray(r.q, q);
  lane::ReferenceInRing<double>(q, r.f1, r.f2, mu1, mu2, v);
  if (ring.frame == RingFrame::kLeader) {
    double r9[9];
    ToArray(R, r9);
    const double vq[3] = {v[0], v[1], v[2]};
    for (int i = 0; i < 3; ++i) v[i] = lane::RotatedRow<double>(r9, vq, i);
  }
  if (vref_max < std::numeric_limits<double>::infinity()) lane::CapNorm<double>(v, vref_max);
  return ToVec3(v);
}

Vec3 RingFeedForward(const RingParams& ring, const Mat3& R, const Vec3& omega, const Vec3& p_d) {
  double w[3], b[3], ff[3];
  ToArray(omega, w);
  ToArray(p_d, b);
  if (ring.frame == RingFrame::kInertial) {
    double r9[9], center[3];
    ToArray(R, r9);
    ToArray(ring.center, center);
    for (int i = 0; i < 3; ++i) b[i] = lane::RotatedCentre<double>(r9, center, i);
  }
  lane::Cross<double>(w, b, ff);
  return ToVec3(ff);
}

}  // namespace ringtune
