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
//
// The loop is compiled in the library (it is the model kernel, core/kernel.h, at width 1), with
// the library's own floating-point flags: a program built with any flags gets the bits of the
// CLI. Only the observer is compiled in the caller's translation unit.
#pragma once

#include <type_traits>

#include "ringtune/core/model.h"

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

/// A reference to an observer callable, for the compiled loop: one indirect call per sample.
class SampleSink {
 public:
  template <class F, class = std::enable_if_t<!std::is_same<std::decay_t<F>, SampleSink>::value>>
  SampleSink(F& f)  // NOLINT(google-explicit-constructor): a view of the callable
      : ctx_(const_cast<void*>(static_cast<const void*>(&f))),
        fn_([](void* c, const Sample& s) { (*static_cast<F*>(c))(s); }) {}
  void operator()(const Sample& s) const { fn_(ctx_, s); }

 private:
  void* ctx_;
  void (*fn_)(void*, const Sample&);
};

/// Runs the closed loop from InitialState() to T (or divergence), calling observer at every
/// sample. The reference's feed-forward (UsesFeedForward) is decided here, once.
SimStatus SimulateTo(const Plant& plant, const Gains& gains, SampleSink observer);

/// SimulateTo() with any callable taking const Sample&.
template <class Observer>
SimStatus Simulate(const Plant& plant, const Gains& gains, Observer&& observer) {
  return SimulateTo(plant, gains, SampleSink(observer));
}

}  // namespace ringtune
