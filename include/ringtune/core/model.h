/// \file
/// The closed loop of spec section 1: structure, gains, state and the continuous-time dynamics.
///
/// Following Drake's split, three plain types are kept apart:
/// \code{.unparsed}
///   Plant  - the structure of one scenario, fixed for a run (leader, ring, limits, filter, ...);
///   Gains  - what the tuner changes between evaluations (mu1, mu2, k, k2, k3, vref_max);
///   State  - what RK4 integrates (p_f, v_f, xi, x1, x2).
/// \endcode
/// The dynamics themselves are the model kernel's (core/kernel_model.h, in the source tree),
/// compiled in the library and run by Simulate().
#pragma once

#include <cmath>
#include <limits>

#include "ringtune/core/leader.h"
#include "ringtune/core/ring.h"
#include "ringtune/core/types.h"

namespace ringtune {

/// +infinity: the value of an optional limit that is off (Gains::vref_max, FilterParams' limits).
constexpr double kInf = std::numeric_limits<double>::infinity();

/// The tuned parameters (the config's `gains` section). With f in m^2 and J in m, (11) gives
/// v_ref in m/s when mu1 is in m^2 s and mu2 in s.
struct Gains {
  double mu1 = 10.0;       ///< LM damping on I, m^2 s, > 0
  double mu2 = 2.0;        ///< LM weight on the approximate Hessian J^T J, s, >= 0 (0 = gradient)
  double k = 0.5;          ///< anti-windup decay rate, 1/s, > 0
  double k2 = 2.0;         ///< linear sliding gain, 1/s, > 0
  double k3 = 1.0;         ///< switching gain, m/s^2, >= 0
  double vref_max = kInf;  ///< norm cap on v_ref, m/s (+inf = none)
};

/// The switching function sw(s) of the controller (20), per axis (`controller.switching`).
enum class Switching {
  kTanh,  ///< "tanh": sw(s) = tanh(beta s)
  kSign   ///< "sign": sw(s) = sign(s)
};

/// The sliding-mode controller's structure (the config's `controller` section).
struct ControllerParams {
  Vec3 ubar{10.0, 5.0, 5.0};  ///< per-axis acceleration limits ubar_i of (16), m/s^2, > 0
  Switching switching = Switching::kTanh;  ///< the switching function sw(s)
  double beta = 5.0;          ///< tanh(beta s) slope, s/m, > 0 (unused with kSign)
};

/// Farrell-style second-order command filter, per axis (the config's `filter` section).
struct FilterParams {
  double wn = 20.0;                ///< natural frequency, rad/s, > 0
  double zeta = 0.9;               ///< damping ratio, > 0
  double magnitude_limit = kInf;   ///< S_M, m/s (+inf = off)
  double rate_limit = kInf;        ///< S_R, m/s^2 (+inf = off)
};

/// Disturbance acceleration w(t) = constant + amplitude .* sin(2 pi freq .* t + phase), inertial
/// (the config's `disturbance` section).
struct Disturbance {
  Vec3 constant = Vec3::Zero();        ///< m/s^2 (a steady wind's effect)
  Vec3 gust_amplitude = Vec3::Zero();  ///< m/s^2, >= 0
  Vec3 gust_frequency = Vec3::Zero();  ///< Hz, >= 0
  Vec3 gust_phase = Vec3::Zero();      ///< rad

  /// True if some axis has a non-zero gust amplitude.
  bool HasGust() const { return gust_amplitude.cwiseAbs().maxCoeff() > 0.0; }
};

/// Follower initial condition, resolved to the inertial frame.
struct FollowerInit {
  Vec3 position{-350.0, -520.0, 1010.0};  ///< p_f(0), m
  Vec3 velocity{25.0, 0.0, 0.0};          ///< v_f(0), m/s
};

/// Integration settings and divergence bounds (the config's `sim` section). Every field is > 0.
struct SimSettings {
  double dt = 0.01;              ///< RK4 step, s, <= T
  double T = 60.0;               ///< horizon, s (a whole multiple of dt, at most 1e8 steps)
  double max_distance = 1e5;     ///< |p_f - p_l| beyond this is divergence, m
  double max_speed = 1e4;        ///< |v_f - v_l| beyond this is divergence, m/s
  /// Any |xi_i|, |x1_i| (m/s) or |x2_i| (m/s^2) beyond this is divergence.
  double max_internal = 1e9;

  /// N = T / dt, the number of steps (T is validated to be a multiple of dt).
  long Steps() const { return std::lround(T / dt); }
};

/// The structure of one closed-loop scenario: everything but the Gains. MakePlant() builds one
/// from a Config and a ScenarioSpec. Plain data; a const Plant may be shared between threads.
struct Plant {
  LeaderModel leader;           ///< the leader's motion
  RingParams ring;              ///< the ring, relative to the leader
  ReferenceParams reference;    ///< how v_ref is formed
  ControllerParams controller;  ///< acceleration limits and switching function
  FilterParams filter;          ///< the command filter
  Disturbance disturbance;      ///< w(t) acting on the follower
  FollowerInit follower;        ///< the follower's initial condition
  SimSettings sim;              ///< step, horizon and divergence bounds
};

/// The integrated state.
struct State {
  Vec3 p = Vec3::Zero();   ///< p_f, m
  Vec3 v = Vec3::Zero();   ///< v_f, m/s
  Vec3 xi = Vec3::Zero();  ///< anti-windup term, m/s
  Vec3 x1 = Vec3::Zero();  ///< filtered v_ref, m/s
  Vec3 x2 = Vec3::Zero();  ///< its derivative estimate dv_ref, m/s^2
};

/// Algebraic outputs of the loop at one (t, x): what a sample reports.
struct Outputs {
  RingResidual ring;         ///< q, f1 and f2 at this state
  Vec3 vref = Vec3::Zero();  ///< unfiltered v_ref, m/s: (11), capped, plus any feed-forward term
  Vec3 s = Vec3::Zero();     ///< sliding variable, m/s
  Vec3 ud = Vec3::Zero();    ///< designed control (20), m/s^2
  Vec3 u = Vec3::Zero();     ///< saturated control (16), m/s^2
};

/// Whether the plant's reference carries the feed-forward term: asked for, and a leader whose
/// frame turns. With R constant the term is exactly zero, so it is left out rather than added
/// (adding +0.0 could still flip the sign of a zero), and the run is the paper's, bit for bit.
inline bool UsesFeedForward(const Plant& plant) {
  return plant.reference.feedforward && plant.leader.Rotates();
}

}  // namespace ringtune
