// ring.h's functions: the kernel's equations (core/kernel_model.h) at width 1.
#include "ringtune/core/ring.h"

#include <limits>

#include "core/kernel_model.h"

namespace ringtune {
namespace {

void RowMajor(const Mat3& R, double out[9]) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[3 * r + c] = R(r, c);
}

}  // namespace

RingResidual EvalRing(const RingParams& ring, const Mat3& R, const Vec3& p_d) {
  double r9[9];
  RowMajor(R, r9);
  const double pd[3] = {p_d[0], p_d[1], p_d[2]};
  const double center[3] = {ring.center[0], ring.center[1], ring.center[2]};
  double q[3];
  if (ring.frame == RingFrame::kInertial) {
    double rc[3];
    for (int i = 0; i < 3; ++i) rc[i] = lane::RotatedCentre<double>(r9, center, i);
    lane::RingOffsetInertial<double>(pd, rc, q);
  } else {
    lane::RingOffsetLeader<double>(r9, pd, center, q);
  }
  RingResidual r;
  r.q = Vec3(q[0], q[1], q[2]);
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
  const double qa[3] = {q[0], q[1], q[2]};
  double radial, e;
  lane::RingChannels<double>(qa, ring.radius, &radial, &e);
  return e;
}

Vec3 ReferenceVelocity(const RingParams& ring, const Mat3& R, const RingResidual& r, double mu1,
                       double mu2, double vref_max) {
  const double q[3] = {r.q[0], r.q[1], r.q[2]};
  double v[3];
  lane::ReferenceInRing<double>(q, r.f1, r.f2, mu1, mu2, v);
  if (ring.frame == RingFrame::kLeader) {
    double r9[9];
    RowMajor(R, r9);
    const double vq[3] = {v[0], v[1], v[2]};
    for (int i = 0; i < 3; ++i) v[i] = lane::RotatedRow<double>(r9, vq, i);
  }
  if (vref_max < std::numeric_limits<double>::infinity()) lane::CapNorm<double>(v, vref_max);
  return Vec3(v[0], v[1], v[2]);
}

Vec3 RingFeedForward(const RingParams& ring, const Mat3& R, const Vec3& omega, const Vec3& p_d) {
  const double w[3] = {omega[0], omega[1], omega[2]};
  double b[3] = {p_d[0], p_d[1], p_d[2]};
  if (ring.frame == RingFrame::kInertial) {
    double r9[9];
    RowMajor(R, r9);
    const double center[3] = {ring.center[0], ring.center[1], ring.center[2]};
    for (int i = 0; i < 3; ++i) b[i] = lane::RotatedCentre<double>(r9, center, i);
  }
  double ff[3];
  lane::Cross<double>(w, b, ff);
  return Vec3(ff[0], ff[1], ff[2]);
}

}  // namespace ringtune
