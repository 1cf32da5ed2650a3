// Fixed-step RK4 simulation of the closed loop, streaming samples to an observer.
//
//   ringtune::Plant plant = ...;           // structure of one scenario
//   ringtune::Gains gains;                 // the paper's defaults
//   MyObserver obs;                        // any callable taking const Sample&
//   ringtune::SimStatus st = ringtune::Simulate(plant, gains, obs);
//
// The observer is called at every step boundary t_k = k*dt, k = 0..N, with the state and the
// loop's outputs there. Nothing is stored, nothing is allocated inside the loop, and the
// arithmetic is in a fixed order, so a rerun is bit-identical. A state that becomes non-finite
// or leaves SimSettings' bounds stops the run; the observer has then seen samples 0..k only
// (all finite) and the status says why.
#pragma once

#include <cmath>

#include "core/model.h"

namespace ringtune {

/// One sample at a step boundary. References are valid during the observer call only.
struct Sample {
  long k;                     ///< step index
  double t;                   ///< k * dt, s
  const LeaderState& leader;
  const State& x;
  const Outputs& out;
  double ring_error;          ///< distance to the nearest point of the ring, m
};

enum class Termination {
  kCompleted,  ///< reached T
  kNonFinite,  ///< a state component became NaN or Inf
  kDistance,   ///< |p_f - p_l| > max_distance
  kSpeed,      ///< |v_f - v_l| > max_speed
  kInternal,   ///< |xi|, |x1| or |x2| > max_internal
};

const char* TerminationName(Termination t);

struct SimStatus {
  Termination termination = Termination::kCompleted;
  long steps = 0;      ///< steps completed; the last sample observed is k = steps (-1: none)
  double t_end = 0.0;  ///< time of the last observed sample, s
  bool diverged() const { return termination != Termination::kCompleted; }
};

/// p_f(0), v_f(0), xi(0) = 0, x1(0) = v_ref(0), x2(0) = 0.
State InitialState(const Plant& plant, const Gains& gains);

/// Checks a freshly integrated state against the divergence rules.
Termination CheckState(const SimSettings& sim, const LeaderState& leader, const State& x);

template <class Observer>
SimStatus Simulate(const Plant& plant, const Gains& gains, Observer&& observer) {
  const double dt = plant.sim.dt;
  const double half = 0.5 * dt;
  const long n = plant.sim.Steps();
  State x = InitialState(plant, gains);
  Exogenous ex0 = EvalExogenous(plant, 0.0);
  State k1, k2, k3, k4;
  Outputs out, scratch;
  SimStatus status;
  // A non-finite or out-of-bounds initial state is never observed.
  const Termination initial = CheckState(plant.sim, ex0.leader, x);
  if (initial != Termination::kCompleted) {
    status.termination = initial;
    status.steps = -1;
    return status;
  }
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    Derivatives(plant, gains, ex0, x, &k1, &out);
    observer(Sample{k, t, ex0.leader, x, out, RingError(plant.ring, out.ring.q)});
    status.steps = k;
    status.t_end = t;
    if (k == n) break;

    const Exogenous exh = EvalExogenous(plant, t + half);
    const Exogenous ex1 = EvalExogenous(plant, static_cast<double>(k + 1) * dt);
    Derivatives(plant, gains, exh, Axpy(x, half, k1), &k2, &scratch);
    Derivatives(plant, gains, exh, Axpy(x, half, k2), &k3, &scratch);
    Derivatives(plant, gains, ex1, Axpy(x, dt, k3), &k4, &scratch);
    const double h6 = dt / 6.0;
    x.p += h6 * (k1.p + 2.0 * k2.p + 2.0 * k3.p + k4.p);
    x.v += h6 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
    x.xi += h6 * (k1.xi + 2.0 * k2.xi + 2.0 * k3.xi + k4.xi);
    x.x1 += h6 * (k1.x1 + 2.0 * k2.x1 + 2.0 * k3.x1 + k4.x1);
    x.x2 += h6 * (k1.x2 + 2.0 * k2.x2 + 2.0 * k3.x2 + k4.x2);

    const Termination term = CheckState(plant.sim, ex1.leader, x);
    if (term != Termination::kCompleted) {
      status.termination = term;
      break;
    }
    ex0 = ex1;
  }
  return status;
}

}  // namespace ringtune
