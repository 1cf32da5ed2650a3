// The model's equations as Eigen-typed scalar functions, for the tests: the kernel's templates
// (core/kernel_model.h, core/kernel_exogenous.h) at width 1, the functions the simulator runs.
// Tests that check an equation (against a general solve, a finite difference, the spec's
// formula) call it through these.
#pragma once

#include <cmath>
#include <limits>

#include "core/kernel_exogenous.h"
#include "core/kernel_model.h"
#include "core/lane_setup.h"
#include "ringtune/core/model.h"
#include "ringtune/core/ring.h"

namespace ringtune {
namespace {

using internal::ToArray;
using internal::ToVec3;

/// Everything outside the state at one time: leader kinematics and the disturbance.
struct Exogenous {
  LeaderState leader;
  Vec3 w = Vec3::Zero();
};

inline RingResidual EvalRing(const RingParams& ring, const Mat3& R, const Vec3& p_d) {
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

inline Mat23 RingJacobian(const RingParams& ring, const Mat3& R, const RingResidual& r) {
  Mat23 jq;
  jq << r.q.x(), 0.0, 0.0,  //
      0.0, r.q.y(), r.q.z();
  if (ring.frame == RingFrame::kInertial) return jq;
  return jq * R.transpose();
}

inline double RingError(const RingParams& ring, const Vec3& q) {
  double qa[3], radial, e;
  ToArray(q, qa);
  lane::RingChannels<double>(qa, ring.radius, &radial, &e);
  return e;
}

inline Vec3 ReferenceVelocity(const RingParams& ring, const Mat3& R, const RingResidual& r,
                              double mu1, double mu2, double vref_max) {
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

inline Vec3 RingFeedForward(const RingParams& ring, const Mat3& R, const Vec3& omega,
                            const Vec3& p_d) {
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

/// w(t): the kernel's EvalWind() at width 1.
inline Vec3 EvalDisturbance(const Disturbance& d, double t) {
  lane::LaneConst<double> c{};
  for (int i = 0; i < 3; ++i) {
    c.w_const[i] = d.constant[i];
    c.gust_amp[i] = d.gust_amplitude[i];
    c.gust_w[i] = (2.0 * M_PI) * d.gust_frequency[i];
    c.gust_phase[i] = d.gust_phase[i];
    c.gust[i] = d.HasGust() && d.gust_amplitude[i] != 0.0;
    c.all_gust[i] = c.gust[i];
    c.any_gust = c.any_gust || c.gust[i];
  }
  double w[3];
  lane::EvalWind<double>(c, t, w);
  return internal::ToVec3(w);
}

/// The leader and the disturbance at t.
inline Exogenous EvalExogenous(const Plant& plant, double t) {
  return Exogenous{plant.leader.Eval(t), EvalDisturbance(plant.disturbance, t)};
}

/// dx/dt of the closed loop at (t, x) and the outputs there; feedforward: v_ref gains the
/// feed-forward term after the cap (false: the paper's loop).
inline void Derivatives(const Plant& plant, const Gains& g, const Exogenous& ex, const State& x,
                        State* dx, Outputs* out, bool feedforward = false) {
  LaneScenario lane;
  internal::FillLaneForcing(plant, &lane);
  lane.feedforward = feedforward;
  const LaneScenario* ptr = &lane;
  lane::LaneConst<double> c{};
  lane::BuildConst<double>(&ptr, 1, &c);
  c.all_straight = false;  // R c^L from ex.leader.R, whatever the leader's kind
  GroupShared s;
  internal::FillShared(plant, g, &s);
  using internal::ToArray;
  using internal::ToVec3;
  lane::LeaderLanes<double> l;
  ToArray(ex.leader.p, l.p);
  ToArray(ex.leader.v, l.v);
  ToArray(ex.leader.a, l.a);
  ToArray(ex.leader.R, l.R);
  l.wz = ex.leader.omega[2];
  l.chi = ex.leader.chi;
  double xs[15], d[15];
  ToArray(ex.w, l.w);
  ToArray(x, xs);
  lane::SampleLanes<double> o;
  lane::LaneDerivatives<double, true, true>(s, c, l, xs, d, &o);
  *dx = internal::ToState(d);
  out->ring.q = ToVec3(o.q);
  out->ring.f1 = o.f1;
  out->ring.f2 = o.f2;
  out->vref = ToVec3(o.vref);
  out->s = ToVec3(o.s);
  out->ud = ToVec3(o.ud);
  out->u = ToVec3(o.u);
}

}  // namespace
}  // namespace ringtune
