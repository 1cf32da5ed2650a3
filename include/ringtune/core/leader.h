/// \file
/// Leader motion models: deterministic functions of time.
///
/// Every kind returns position, velocity, acceleration and the angles (gamma, chi) of
/// R = Rz(chi) * Ry(gamma) at any time t, analytically, so the simulator never integrates the
/// leader. Velocity is V * R * e1 (spec section 1). Note that with the paper's Ry, a positive
/// gamma points e1 *down* (v_z = -V sin(gamma)) although the inertial z axis points up.
///
/// \code{.unparsed}
///   straight: constant V along (gamma0, chi0).
///   sturn:    gamma = 0, chi(t) = chi0 + A sin(2 pi t / P). The position integral has no
///             elementary form; it is evaluated exactly through the Jacobi-Anger expansion
///             cos(A sin w t) = J0(A) + 2 sum_n J_2n(A) cos(2n w t),
///             sin(A sin w t) = 2 sum_n J_(2n-1)(A) sin((2n-1) w t),
///             with the Bessel coefficients computed once, at construction, and the series
///             truncated where |J_n(A)| < 1e-18.
///   turn:     constant course rate, chi(t) = chi0 + omega t, constant gamma0 (a level circle
///             for gamma0 = 0, a helix otherwise).
/// \endcode
///
/// Every kind flies at a constant gamma, so the leader frame turns about the inertial z axis
/// only: dR/dt = [omega]_x R with omega = (0, 0, dchi/dt), also analytic (LeaderState::omega).
#pragma once

#include <array>
#include <string>

#include "ringtune/core/types.h"

namespace ringtune {

/// The leader's motion model (the config's `leader.kind`).
enum class LeaderKind {
  kStraight,  ///< "straight": constant V along (gamma0, chi0)
  kSturn,     ///< "sturn": level flight, chi(t) = chi0 + A sin(2 pi t / P)
  kTurn       ///< "turn": constant gamma0, chi(t) = chi0 + omega t
};

/// The config name of a kind: "straight", "sturn" or "turn" ("?" for a value outside the enum).
/// Returns a static string.
const char* LeaderKindName(LeaderKind kind);

/// User-facing leader parameters (the config's `leader` section). Angles in rad, lengths in m,
/// times in s. A field marked with kinds applies to those kinds only; the others ignore it.
struct LeaderParams {
  LeaderKind kind = LeaderKind::kStraight;  ///< the motion model
  Vec3 position{-300.0, -500.0, 1000.0};  ///< p_l(0), m
  double speed = 30.0;                    ///< V, m/s, >= 0
  double gamma0 = 0.0;                    ///< flight-path angle, rad, [-1.5, 1.5] (straight, turn)
  double chi0 = 0.0;                      ///< initial course, rad, in [-2 pi, 2 pi]
  double amplitude = 0.6;                 ///< sturn: A, rad, in [-pi, pi]
  double period = 40.0;                   ///< sturn: P, s, > 0
  double turn_rate = 0.05;                ///< turn: omega, rad/s, in [-10, 10]
};

/// Leader kinematics at one instant, in the inertial frame.
struct LeaderState {
  Vec3 p = Vec3::Zero();  ///< position p_l, m
  Vec3 v = Vec3::Zero();  ///< velocity V R e1, m/s
  Vec3 a = Vec3::Zero();  ///< acceleration a_l, m/s^2
  Mat3 R = Mat3::Identity();  ///< R = Rz(chi) Ry(gamma): leader frame -> inertial
  double gamma = 0.0;     ///< flight-path angle, rad (gamma0; 0 for the sturn)
  double chi = 0.0;       ///< course, rad
  /// Angular velocity of the leader frame, inertial, rad/s: dR/dt = [omega]_x R. Every kind
  /// holds gamma constant, so omega = (0, 0, dchi/dt).
  Vec3 omega = Vec3::Zero();
};

/// A leader model ready to evaluate. Construction precomputes what the kind needs (the Bessel
/// coefficients of the sturn); Eval() is pure, allocation-free and thread-safe.
class LeaderModel {
 public:
  /// The most Bessel terms J_n(A), n = 0..kMaxTerms-1, that the sturn's series keeps.
  static constexpr int kMaxTerms = 64;

  /// The default leader: LeaderParams{} (straight, the paper's example).
  LeaderModel() : LeaderModel(LeaderParams{}) {}
  /// Precomputes the constants of `params`. Does not validate them (config loading does):
  /// a sturn needs period != 0.
  explicit LeaderModel(const LeaderParams& params);

  /// The parameters the model was built from.
  const LeaderParams& params() const { return params_; }
  /// The leader's exact kinematics at time `t`, s (any finite t; t = 0 is the start of a run).
  LeaderState Eval(double t) const;
  /// False if R(t) is constant (omega = 0 at every t): a straight leader, a turn at rate 0 or
  /// an S-turn of amplitude 0.
  bool Rotates() const;

  // The precomputed constants, which the simulator's kernel reads (core/lane_setup.cc, in the
  // source tree).
  /// R at (gamma0, chi0), the rotation of a straight leader.
  const Mat3& rotation0() const { return rotation0_; }
  /// V R(gamma0, chi0) e1, m/s, the velocity of a straight leader.
  const Vec3& velocity0() const { return velocity0_; }
  /// cos(gamma0).
  double cos_gamma0() const { return cos_gamma0_; }
  /// sin(gamma0).
  double sin_gamma0() const { return sin_gamma0_; }
  /// cos(chi0).
  double cos_chi0() const { return cos_chi0_; }
  /// sin(chi0).
  double sin_chi0() const { return sin_chi0_; }
  /// sturn: J_n(A) for n < terms(); zero for the other kinds.
  const std::array<double, kMaxTerms>& bessel() const { return bessel_; }
  /// sturn: the position series' coefficients 2 J_n(A) / (n w), w = 2 pi / P, s, for
  /// 1 <= n < terms(); element 0 and the other kinds' are zero.
  const std::array<double, kMaxTerms>& series() const { return series_; }
  /// sturn: the number of Bessel terms kept, in [1, kMaxTerms]; 0 for the other kinds.
  int terms() const { return terms_; }

 private:
  LeaderParams params_;
  // Precomputed at construction (Eval() is in the simulator's innermost loop): the rotation
  // and velocity of a straight leader, and the sines and cosines of the constant angles.
  Mat3 rotation0_ = Mat3::Identity();
  Vec3 velocity0_ = Vec3::Zero();
  double cos_gamma0_ = 1.0, sin_gamma0_ = 0.0;
  double cos_chi0_ = 1.0, sin_chi0_ = 0.0;
  // sturn: J_n(A) for n = 0..terms_-1, and the position series' coefficients 2 J_n(A) / (n w)
  // for n >= 1 (one product per term at each Eval(), no division).
  std::array<double, kMaxTerms> bessel_{};
  std::array<double, kMaxTerms> series_{};
  int terms_ = 0;
};

}  // namespace ringtune
