/// \file
/// The ring (7)-(8) and how the reference velocity (11) is formed: plain data. The equations are
/// the model kernel's (core/kernel_model.h, in the source tree), which the simulator runs.
#pragma once

#include "ringtune/core/types.h"

namespace ringtune {

/// Which frame the ring's residuals are written in (the config's `ring.frame`; docs/model.md,
/// "The ring and its residuals").
enum class RingFrame {
  kInertial,  ///< q = p_d - R c^L (the paper's choice)
  kLeader,    ///< q = R^T p_d - c^L (the ring's plane turns with the leader)
};

/// The ring the follower must reach: its centre and radius relative to the leader (the config's
/// `ring` section).
struct RingParams {
  Vec3 center{-10.0, 0.0, 0.0};  ///< c^L, m, in the leader frame
  double radius = 10.0;          ///< Rr, m, > 0
  RingFrame frame = RingFrame::kInertial;  ///< the frame the residuals are written in
};

/// How the reference velocity is formed (the config's `reference` section).
struct ReferenceParams {
  /// Add the ring's own motion to (11) (see UsesFeedForward()). false is the paper's reference.
  bool feedforward = false;
};

/// The residuals (7)-(8) at one relative position; the follower is on the ring when f1 = f2 = 0.
struct RingResidual {
  Vec3 q = Vec3::Zero();  ///< offset from the ring centre, in the ring's frame, m
  double f1 = 0.0;        ///< q_x^2, m^2
  double f2 = 0.0;        ///< q_y^2 + q_z^2 - Rr^2, m^2
};

}  // namespace ringtune
