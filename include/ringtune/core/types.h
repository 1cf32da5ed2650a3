// Basic linear-algebra aliases shared by every ringtune module.
#pragma once

#include <Eigen/Core>

#include "ringtune/core/lane_math.h"

namespace ringtune {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec2 = Eigen::Vector2d;
using Mat23 = Eigen::Matrix<double, 2, 3>;

/// Rz(chi) * Ry(gamma), exactly as in the paper's (6): leader frame -> inertial.
inline Mat3 LeaderRotation(double gamma, double chi) {
  double cg, sg, cc, sc;
  lane::SinCos(gamma, &sg, &cg);
  lane::SinCos(chi, &sc, &cc);
  Mat3 r;
  r << cc * cg, -sc, cc * sg,  //
      sc * cg, cc, sc * sg,    //
      -sg, 0.0, cg;
  return r;
}

}  // namespace ringtune
