// Ring residuals (7)-(8), their Jacobian (10), the reference velocity (11) and its optional
// feed-forward of the ring's own motion (RingFeedForward).
//
// The functions are compiled in the library: each is the model kernel's equation
// (core/kernel_model.h) at width 1, the one the simulator runs.
#pragma once

#include "ringtune/core/types.h"

namespace ringtune {

/// Which frame the ring's residuals are written in (spec section 1).
enum class RingFrame {
  kInertial,  ///< q = p_d - R c^L (the paper's choice)
  kLeader,    ///< q = R^T p_d - c^L (the ring's plane turns with the leader)
};

struct RingParams {
  Vec3 center{-10.0, 0.0, 0.0};  ///< c^L, m, in the leader frame
  double radius = 10.0;          ///< Rr, m
  RingFrame frame = RingFrame::kInertial;
};

/// How the reference velocity is formed (the config's `reference` section).
struct ReferenceParams {
  /// Add the ring's own motion to (11) (RingFeedForward). false is the paper's reference.
  bool feedforward = false;
};

/// Residuals at one relative position.
struct RingResidual {
  Vec3 q = Vec3::Zero();  ///< offset from the ring centre, in the ring's frame, m
  double f1 = 0.0;        ///< q_x^2, m^2
  double f2 = 0.0;        ///< q_y^2 + q_z^2 - Rr^2, m^2
};

/// q, f1 and f2 for a relative position p_d = p_f - p_l (inertial) and leader rotation R.
RingResidual EvalRing(const RingParams& ring, const Mat3& R, const Vec3& p_d);

/// J of (10), without the factor 2 (so the true df/dp_d is 2 J). In the leader frame J = J_q R^T.
Mat23 RingJacobian(const RingParams& ring, const Mat3& R, const RingResidual& r);

/// Distance from the point q (ring frame) to the nearest point of the ring, m.
double RingError(const RingParams& ring, const Vec3& q);

/// The reference velocity (11), v_ref = -(mu1 I + mu2 J^T J)^-1 J^T f, with the optional norm
/// cap |v_ref| <= vref_max (pass +inf for none).
///
/// The 3x3 system is solved exactly, not inverted numerically. In the ring's coordinates
/// J_q^T J_q is block-diagonal: an x block q_x^2 and a y-z block g g^T with g = (q_y, q_z). So
/// M = mu1 I + mu2 J_q^T J_q is diagonal in x and a rank-one update of mu1 I in y-z, and
/// Sherman-Morrison gives M^-1 g = g / (mu1 + mu2 |g|^2) with no loss of symmetry:
///   v_q = -( q_x f1 / (mu1 + mu2 q_x^2),  g f2 / (mu1 + mu2 |g|^2) ).
/// In the leader frame J = J_q R^T and M^-1 = R (mu1 I + mu2 J_q^T J_q)^-1 R^T, so v_ref = R v_q.
/// Tests check this against a general symmetric solve of the full system.
/// @pre mu1 > 0, mu2 >= 0.
Vec3 ReferenceVelocity(const RingParams& ring, const Mat3& R, const RingResidual& r, double mu1,
                       double mu2, double vref_max);

/// The feed-forward term of the reference: the velocity, relative to the leader, at which the
/// ring carries the point p_d along, so that v_ref + this term makes q follow the flow of (11)
/// exactly whatever the leader's rotation (dR/dt = [omega]_x R, omega from the leader model).
///   inertial frame, q = p_d - R c^L:    dq/dt = (v_f - v_l) - dR/dt c^L, so the term is
///                                       d(R c^L)/dt = omega x (R c^L);
///   leader frame,   q = R^T p_d - c^L:  dq/dt = dR^T/dt p_d + R^T (v_f - v_l)
///                                             = R^T ((v_f - v_l) - omega x p_d),
///                                       so (v_ref = R v_q) the term is omega x p_d
///                                       = dR/dt R^T p_d.
/// With either term, v_f - v_l = v_ref + term gives dq/dt = v_q, the ring-frame flow of (11).
Vec3 RingFeedForward(const RingParams& ring, const Mat3& R, const Vec3& omega, const Vec3& p_d);

}  // namespace ringtune
