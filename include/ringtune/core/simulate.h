/// \file
/// Fixed-step RK4 simulation of the closed loop, streaming samples to an observer.
///
/// \code
///   ringtune::Plant plant = ...;           // structure of one scenario
///   ringtune::Gains gains;                 // the paper's defaults
///   MyObserver obs;                        // any callable taking const Sample&
///   ringtune::SimStatus st = ringtune::Simulate(plant, gains, obs);
/// \endcode
///
/// The observer is called at every step boundary t_k = k*dt, k = 0..N, with the state and the
/// loop's outputs there. Nothing is stored, nothing is allocated inside the loop, and the
/// arithmetic is in a fixed order, so a rerun is bit-identical. A state that becomes non-finite
/// or leaves SimSettings' bounds stops the run; the observer has then seen samples 0..k only
/// (all finite) and the status says why.
///
/// The loop is compiled in the library (it is the model kernel, core/kernel.h, at width 1), with
/// the library's own floating-point flags: a program built with any flags gets the bits of the
/// CLI. Only the observer is compiled in the caller's translation unit.
#pragma once

#include <type_traits>

#include "ringtune/core/model.h"

namespace ringtune {

/// One sample at a step boundary. References are valid during the observer call only.
struct Sample {
  long k;                     ///< step index, 0..N
  double t;                   ///< k * dt, s
  const LeaderState& leader;  ///< the leader at t
  const State& x;             ///< the integrated state at t
  const Outputs& out;         ///< the loop's outputs at (t, x)
  double ring_error;          ///< distance to the nearest point of the ring, m
};

/// Why a run stopped (the divergence rules are CheckState()'s).
enum class Termination {
  kCompleted,  ///< reached T
  kNonFinite,  ///< a state component became NaN or Inf
  kDistance,   ///< |p_f - p_l| > max_distance
  kSpeed,      ///< |v_f - v_l| > max_speed
  kInternal,   ///< |xi|, |x1| or |x2| > max_internal
};

/// The report name of a termination: "completed", "non_finite", "distance", "speed" or
/// "internal" ("?" for a value outside the enum). Returns a static string.
const char* TerminationName(Termination t);

/// How a run ended.
struct SimStatus {
  Termination termination = Termination::kCompleted;  ///< kCompleted, or the divergence found
  long steps = 0;      ///< steps completed; the last sample observed is k = steps (-1: none)
  double t_end = 0.0;  ///< time of the last observed sample, s
  /// True unless the run reached T.
  bool diverged() const { return termination != Termination::kCompleted; }
};

/// The state at t = 0: p_f(0), v_f(0) from plant.follower, xi(0) = 0, x1(0) = v_ref(0) (with the
/// feed-forward when UsesFeedForward()), x2(0) = 0.
State InitialState(const Plant& plant, const Gains& gains);

/// Checks a freshly integrated state against the divergence rules, in this order: any
/// non-finite component (kNonFinite), |p_f - p_l| > max_distance (kDistance),
/// |v_f - v_l| > max_speed (kSpeed), the largest |xi_i|, |x1_i|, |x2_i| > max_internal
/// (kInternal). Only leader.p and leader.v are read. Returns kCompleted if none applies.
Termination CheckState(const SimSettings& sim, const LeaderState& leader, const State& x);

/// A reference to an observer callable, for the compiled loop: one indirect call per sample.
class SampleSink {
 public:
  /// A view of `f`, which must outlive the sink (it is not copied).
  template <class F, class = std::enable_if_t<!std::is_same<std::decay_t<F>, SampleSink>::value>>
  SampleSink(F& f)  // NOLINT(google-explicit-constructor): a view of the callable
      : ctx_(const_cast<void*>(static_cast<const void*>(&f))),
        fn_([](void* c, const Sample& s) { (*static_cast<F*>(c))(s); }) {}
  /// Calls the viewed callable with `s`.
  void operator()(const Sample& s) const { fn_(ctx_, s); }

 private:
  void* ctx_;
  void (*fn_)(void*, const Sample&);
};

/// Runs the closed loop from InitialState() to T (or divergence), calling observer at every
/// sample. The reference's feed-forward (UsesFeedForward) is decided here, once. `plant` and
/// `gains` are not validated here (LoadConfig() validates a config's): they must satisfy the
/// ranges their fields document. Reentrant: concurrent calls on one const Plant are safe. An
/// exception thrown by the observer propagates.
/// @return how the run ended; status.steps + 1 samples were observed.
SimStatus SimulateTo(const Plant& plant, const Gains& gains, SampleSink observer);

/// SimulateTo() with any callable taking const Sample& (the observer is called in the calling
/// thread, k = 0, 1, ... in order).
template <class Observer>
SimStatus Simulate(const Plant& plant, const Gains& gains, Observer&& observer) {
  return SimulateTo(plant, gains, SampleSink(observer));
}

}  // namespace ringtune
