/// \file
/// Basic linear-algebra aliases shared by every ringtune module.
#pragma once

#include <Eigen/Core>

namespace ringtune {

/// A 3-vector of doubles: a position (m), a velocity (m/s), an acceleration (m/s^2), ...
using Vec3 = Eigen::Vector3d;
/// A 3x3 matrix of doubles, e.g. the leader rotation R.
using Mat3 = Eigen::Matrix3d;
/// A 2-vector of doubles (not used by the ringtune API).
using Vec2 = Eigen::Vector2d;
/// A 2x3 matrix of doubles, the shape of the residuals' Jacobian J (10) (not used by the
/// ringtune API).
using Mat23 = Eigen::Matrix<double, 2, 3>;

/// Rz(chi) * Ry(gamma), exactly as in the paper's (6): leader frame -> inertial.
/// @param gamma flight-path angle, rad.
/// @param chi course, rad.
/// @return the rotation matrix R (orthonormal, det 1). Pure and thread-safe.
Mat3 LeaderRotation(double gamma, double chi);

}  // namespace ringtune
