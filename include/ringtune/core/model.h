// The closed loop of spec section 1: structure, gains, state and the continuous-time dynamics.
//
// Following Drake's split, three plain types are kept apart:
//   Plant  - the structure of one scenario, fixed for a run (leader, ring, limits, filter, ...);
//   Gains  - what the tuner changes between evaluations (mu1, mu2, k, k2, k3, vref_max);
//   State  - what RK4 integrates (p_f, v_f, xi, x1, x2).
// The dynamics themselves are the model kernel's (core/kernel_model.h, in the source tree),
// compiled in the library and run by Simulate().
#pragma once

#include <cmath>
#include <limits>

#include "ringtune/core/leader.h"
#include "ringtune/core/ring.h"
#include "ringtune/core/types.h"

namespace ringtune {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The tuned parameters. Units: mu1 in m^... (the potential's scale), gains in 1/s.
struct Gains {
  double mu1 = 10.0;       ///< LM damping on I, > 0
  double mu2 = 2.0;        ///< LM weight on the approximate Hessian J^T J, >= 0 (0 = gradient)
  double k = 0.5;          ///< anti-windup decay rate, 1/s, > 0
  double k2 = 2.0;         ///< linear sliding gain, 1/s, > 0
  double k3 = 1.0;         ///< switching gain, m/s^2, >= 0
  double vref_max = kInf;  ///< norm cap on v_ref, m/s (+inf = none)
};

enum class Switching { kTanh, kSign };

struct ControllerParams {
  Vec3 ubar{10.0, 5.0, 5.0};  ///< per-axis acceleration limits, m/s^2
  Switching switching = Switching::kTanh;
  double beta = 5.0;          ///< tanh(beta s) slope, s/m
};

/// Farrell-style second-order command filter, per axis.
struct FilterParams {
  double wn = 20.0;                ///< natural frequency, rad/s
  double zeta = 0.9;               ///< damping ratio
  double magnitude_limit = kInf;   ///< S_M, m/s (+inf = off)
  double rate_limit = kInf;        ///< S_R, m/s^2 (+inf = off)
};

/// Disturbance acceleration w(t) = constant + amplitude .* sin(2 pi freq .* t + phase).
struct Disturbance {
  Vec3 constant = Vec3::Zero();        ///< m/s^2 (a steady wind's effect)
  Vec3 gust_amplitude = Vec3::Zero();  ///< m/s^2
  Vec3 gust_frequency = Vec3::Zero();  ///< Hz
  Vec3 gust_phase = Vec3::Zero();      ///< rad

  bool HasGust() const { return gust_amplitude.cwiseAbs().maxCoeff() > 0.0; }
};

/// Follower initial condition, resolved to the inertial frame.
struct FollowerInit {
  Vec3 position{-350.0, -520.0, 1010.0};  ///< p_f(0), m
  Vec3 velocity{25.0, 0.0, 0.0};          ///< v_f(0), m/s
};

/// Integration settings and divergence bounds.
struct SimSettings {
  double dt = 0.01;              ///< RK4 step, s
  double T = 60.0;               ///< horizon, s (a multiple of dt)
  double max_distance = 1e5;     ///< |p_f - p_l| beyond this is divergence, m
  double max_speed = 1e4;        ///< |v_f - v_l| beyond this is divergence, m/s
  double max_internal = 1e9;     ///< any |xi_i|, |x1_i| or |x2_i| beyond this is divergence

  /// N = T / dt, the number of steps (T is validated to be a multiple of dt).
  long Steps() const { return std::lround(T / dt); }
};

/// The structure of one closed-loop scenario.
struct Plant {
  LeaderModel leader;
  RingParams ring;
  ReferenceParams reference;
  ControllerParams controller;
  FilterParams filter;
  Disturbance disturbance;
  FollowerInit follower;
  SimSettings sim;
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
  RingResidual ring;
  Vec3 vref = Vec3::Zero();  ///< unfiltered (capped) v_ref, m/s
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
