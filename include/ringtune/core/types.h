// Basic linear-algebra aliases shared by every ringtune module.
#pragma once

#include <Eigen/Core>

namespace ringtune {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec2 = Eigen::Vector2d;
using Mat23 = Eigen::Matrix<double, 2, 3>;

/// Rz(chi) * Ry(gamma), exactly as in the paper's (6): leader frame -> inertial.
Mat3 LeaderRotation(double gamma, double chi);

}  // namespace ringtune
