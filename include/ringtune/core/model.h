// The closed loop of spec section 1: structure, gains, state and the continuous-time dynamics.
//
// Following Drake's split, three plain types are kept apart:
//   Plant  - the structure of one scenario, fixed for a run (leader, ring, limits, filter, ...);
//   Gains  - what the tuner changes between evaluations (mu1, mu2, k, k2, k3, vref_max);
//   State  - what RK4 integrates (p_f, v_f, xi, x1, x2).
// Derivatives() receives all three explicitly and allocates nothing.
#pragma once

#include <cmath>
#include <limits>

#include "ringtune/core/lane_math.h"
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
  Vec3 Eval(double t) const {
    if (!HasGust()) return constant;
    Vec3 w = constant;
    for (int i = 0; i < 3; ++i) {
      if (gust_amplitude[i] != 0.0)
        w[i] += gust_amplitude[i] * lane::Sin(2.0 * M_PI * gust_frequency[i] * t + gust_phase[i]);
    }
    return w;
  }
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

  State& operator+=(const State& o) {
    p += o.p, v += o.v, xi += o.xi, x1 += o.x1, x2 += o.x2;
    return *this;
  }
};

/// x + h * d, component-wise.
inline State Axpy(const State& x, double h, const State& d) {
  State r;
  r.p = x.p + h * d.p;
  r.v = x.v + h * d.v;
  r.xi = x.xi + h * d.xi;
  r.x1 = x.x1 + h * d.x1;
  r.x2 = x.x2 + h * d.x2;
  return r;
}

/// Everything outside the state at one time: leader kinematics and the disturbance.
struct Exogenous {
  LeaderState leader;
  Vec3 w = Vec3::Zero();
};

inline Exogenous EvalExogenous(const Plant& plant, double t) {
  return Exogenous{plant.leader.Eval(t), plant.disturbance.Eval(t)};
}

/// Algebraic outputs of the loop at one (t, x): what a sample reports.
struct Outputs {
  RingResidual ring;
  Vec3 vref = Vec3::Zero();  ///< unfiltered (capped) v_ref, m/s
  Vec3 s = Vec3::Zero();     ///< sliding variable, m/s
  Vec3 ud = Vec3::Zero();    ///< designed control (20), m/s^2
  Vec3 u = Vec3::Zero();     ///< saturated control (16), m/s^2
};

inline double Sat(double x, double limit) { return x > limit ? limit : (x < -limit ? -limit : x); }

inline double Switch(const ControllerParams& c, double s) {
  if (c.switching == Switching::kTanh) return lane::Tanh(c.beta * s);
  return s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : 0.0);
}

/// Whether the plant's reference carries the feed-forward term: asked for, and a leader whose
/// frame turns. With R constant the term is exactly zero, so it is left out rather than added
/// (adding +0.0 could still flip the sign of a zero), and the run is the paper's, bit for bit.
inline bool UsesFeedForward(const Plant& plant) {
  return plant.reference.feedforward && plant.leader.Rotates();
}

/// Reference velocity at a state (no filter involved): used for x1(0) = v_ref(0). With the
/// feed-forward (UsesFeedForward), v_ref + RingFeedForward(); the cap applies to (11) alone.
inline Vec3 ReferenceAt(const Plant& plant, const Gains& g, const LeaderState& l, const Vec3& p_f,
                        RingResidual* residual) {
  *residual = EvalRing(plant.ring, l.R, p_f - l.p);
  const Mat3& R = l.R;
  Vec3 v = ReferenceVelocity(plant.ring, R, *residual, g.mu1, g.mu2, g.vref_max);
  if (UsesFeedForward(plant)) v += RingFeedForward(plant.ring, R, l.omega, p_f - l.p);
  return v;
}

/// The controller (20) with saturation (16) and anti-windup (15), from the sliding variable s
/// and its switching term sw, and the state derivative with the command filter's dx2: the
/// tail that Derivatives() and the simulator's specialised loop (LoopDerivatives) share, so
/// both run the same operations in the same order. With kObserve, *out is filled too.
template <bool kObserve>
inline void ControlAndAssemble(const ControllerParams& c, const Gains& g, const Exogenous& ex,
                               const State& x, const RingResidual& ring, const Vec3& vref,
                               const Vec3& s, const Vec3& sw, const Vec3& dx2, State* dx,
                               Outputs* out) {
  const LeaderState& l = ex.leader;
  const double k = g.k, k2 = g.k2, k3 = g.k3;
  Vec3 ud, u, dxi;
  for (int i = 0; i < 3; ++i) {
    ud[i] = l.a[i] + x.x2[i] + k * x.xi[i] - k2 * s[i] - k3 * sw[i];
    u[i] = Sat(ud[i], c.ubar[i]);
    dxi[i] = -k * x.xi[i] + (ud[i] - u[i]);
  }
  if constexpr (kObserve) {
    out->ring = ring;
    out->vref = vref;
    out->s = s;
    out->ud = ud;
    out->u = u;
  }
  dx->p = x.v;
  dx->v = u + ex.w;
  dx->xi = dxi;
  dx->x1 = x.x2;
  dx->x2 = dx2;
}

/// dx/dt of the closed loop at (t, x), with the outputs at that point. kFeedForward is
/// UsesFeedForward(plant), decided once per run by Simulate(): with false this is the paper's
/// loop with no test or term added; with true, v_ref gains RingFeedForward() after the cap,
/// and everything downstream of v_ref (filter, s, saturation, xi) is unchanged.
///
/// Everything is computed into locals first and stored once at the end: *dx and *out may alias
/// nothing the function reads, so the compiler need not reload inputs after each store.
template <bool kFeedForward = false>
inline void Derivatives(const Plant& plant, const Gains& g, const Exogenous& ex, const State& x,
                        State* dx, Outputs* out) {
  const LeaderState& l = ex.leader;
  const ControllerParams& c = plant.controller;
  const FilterParams& fp = plant.filter;

  // ReferenceAt(), written out so that it inlines here.
  const RingResidual ring = EvalRing(plant.ring, l.R, x.p - l.p);
  Vec3 vref = ReferenceVelocity(plant.ring, l.R, ring, g.mu1, g.mu2, g.vref_max);
  if constexpr (kFeedForward) vref += RingFeedForward(plant.ring, l.R, l.omega, x.p - l.p);
  const Vec3 s = (x.v - l.v) - vref + x.xi;

  // Command filter (Farrell et al.), per axis.
  const double two_zw = 2.0 * fp.zeta * fp.wn;
  const double gain = fp.wn / (2.0 * fp.zeta);
  Vec3 dx2;
  if (fp.magnitude_limit == kInf && fp.rate_limit == kInf) {
    // Both limits off: Sat(y, +inf) == y for every y (NaN and +-inf included), so this is the
    // general branch below with the same arithmetic, without the saturations.
    for (int i = 0; i < 3; ++i) dx2[i] = two_zw * (gain * (vref[i] - x.x1[i]) - x.x2[i]);
  } else {
    for (int i = 0; i < 3; ++i) {
      const double target = Sat(vref[i], fp.magnitude_limit);
      const double rate = Sat(gain * (target - x.x1[i]), fp.rate_limit);
      dx2[i] = two_zw * (rate - x.x2[i]);
    }
  }

  // Controller (20) with saturation (16) and anti-windup (15).
  Vec3 sw;
  if (c.switching == Switching::kTanh) {
    const double beta = c.beta;
    for (int i = 0; i < 3; ++i) sw[i] = lane::Tanh(beta * s[i]);
  } else {
    for (int i = 0; i < 3; ++i) sw[i] = Switch(c, s[i]);
  }
  ControlAndAssemble<true>(c, g, ex, x, ring, vref, s, sw, dx2, dx, out);
}

}  // namespace ringtune
