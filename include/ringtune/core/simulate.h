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
#include <limits>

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

/// A sufficient condition for CheckState() == kCompleted, cheap enough for every step: every
/// |xi_i|, |x1_i|, |x2_i| <= max_internal (false for NaN and inf), and the squared distance and
/// speed at most (1 - 16 eps) times the squared bounds. Finite squares imply finite p and v, and
/// the margin covers the rounding of the bound's square and of the sum of squares in any order,
/// so norm() <= bound follows (sqrt rounds monotonically, and the bound is a double). It is
/// only used with finite bounds whose squares are normal numbers. When it fails, CheckState()
/// decides, so the outcome is always exactly CheckState()'s.
struct StateBoundsFastCheck {
  explicit StateBoundsFastCheck(const SimSettings& sim)
      : max_internal(sim.max_internal),
        distance2(sim.max_distance * sim.max_distance * (1.0 - 16.0 * kEps)),
        speed2(sim.max_speed * sim.max_speed * (1.0 - 16.0 * kEps)),
        usable(std::isfinite(sim.max_internal) && std::isfinite(distance2) &&
               std::isfinite(speed2) && distance2 >= kMinNormal && speed2 >= kMinNormal) {}

  bool Completed(const LeaderState& leader, const State& x) const {
    const double d2 = (x.p - leader.p).squaredNorm();
    const double s2 = (x.v - leader.v).squaredNorm();
    // Branch-free: the comparisons are combined as integers (false for NaN, as wanted).
    int ok = int(usable) & int(d2 <= distance2) & int(s2 <= speed2);
    for (int i = 0; i < 3; ++i) {
      ok &= int(std::fabs(x.xi[i]) <= max_internal) & int(std::fabs(x.x1[i]) <= max_internal) &
            int(std::fabs(x.x2[i]) <= max_internal);
    }
    return ok != 0;
  }

  static constexpr double kEps = std::numeric_limits<double>::epsilon();
  static constexpr double kMinNormal = std::numeric_limits<double>::min();
  double max_internal, distance2, speed2;
  bool usable;
};

namespace internal {

/// Derivatives() as the loop needs it, with the run's fixed choices as template parameters:
///   kFast      the paper's loop structure: inertial ring frame, tanh switching, no filter
///              limits, no v_ref cap (RingParams, ControllerParams, FilterParams and Gains are
///              then not asked per stage);
///   kStraight  a straight leader: R is the constant LeaderModel::rotation0(), so R c^L is the
///              constant `Rc` (the same products, computed once);
///   kObserve   fill *out (only the stage at t_k is observed).
/// Element for element the operations of Derivatives<kFeedForward>(), in the same order, so the
/// result is the same bits.
template <bool kFeedForward, bool kFast, bool kStraight, bool kObserve>
inline void LoopDerivatives(const Plant& plant, const Gains& g, const Exogenous& ex,
                            const Vec3& Rc, double rr, const State& x, State* dx, Outputs* out) {
  if constexpr (!kFast) {
    (void)Rc;
    (void)rr;
    Outputs local;
    Derivatives<kFeedForward>(plant, g, ex, x, dx, kObserve ? out : &local);
    return;
  } else {
    const LeaderState& l = ex.leader;
    const ControllerParams& c = plant.controller;
    const FilterParams& fp = plant.filter;
    // EvalRing(), inertial frame.
    RingResidual ring;
    const Vec3 pd = x.p - l.p;
    if constexpr (kStraight) {
      ring.q = pd - Rc;
    } else {
      ring.q = pd - MulRc(l.R, plant.ring.center);
    }
    ring.f1 = ring.q.x() * ring.q.x();
    ring.f2 = ring.q.y() * ring.q.y() + ring.q.z() * ring.q.z() - rr;
    // ReferenceVelocity(), inertial frame, no cap.
    const double qx = ring.q.x(), qy = ring.q.y(), qz = ring.q.z();
    const double ax = ring.f1 / (g.mu1 + g.mu2 * qx * qx);
    const double ayz = ring.f2 / (g.mu1 + g.mu2 * (qy * qy + qz * qz));
    Vec3 vref(-qx * ax, -qy * ayz, -qz * ayz);
    if constexpr (kFeedForward) vref += RingFeedForward(plant.ring, l.R, l.omega, pd);
    const Vec3 s = (x.v - l.v) - vref + x.xi;
    // Command filter, no limits.
    const double two_zw = 2.0 * fp.zeta * fp.wn;
    const double gain = fp.wn / (2.0 * fp.zeta);
    Vec3 dx2;
    for (int i = 0; i < 3; ++i) dx2[i] = two_zw * (gain * (vref[i] - x.x1[i]) - x.x2[i]);
    // Controller (20), tanh switching, with saturation (16) and anti-windup (15).
    const double beta = c.beta;
    Vec3 sw;
    for (int i = 0; i < 3; ++i) sw[i] = lane::Tanh(beta * s[i]);
    ControlAndAssemble<kObserve>(c, g, ex, x, ring, vref, s, sw, dx2, dx, out);
  }
}

/// Whether the plant has the structure of LoopDerivatives()'s kFast.
inline bool FastLoop(const Plant& plant, const Gains& gains) {
  return plant.ring.frame == RingFrame::kInertial &&
         plant.controller.switching == Switching::kTanh &&
         plant.filter.magnitude_limit == kInf && plant.filter.rate_limit == kInf &&
         !(gains.vref_max < std::numeric_limits<double>::infinity());
}

/// Simulate()'s loop, with the feed-forward decided by the caller (kFeedForward ==
/// UsesFeedForward(plant)), kFast == FastLoop() and kStraight == a straight leader.
template <bool kFeedForward, bool kFast, bool kStraight, class Observer>
SimStatus SimulateLoop(const Plant& plant, const Gains& gains, Observer& observer) {
  const double dt = plant.sim.dt;
  const double half = 0.5 * dt;
  const long n = plant.sim.Steps();
  State x = InitialState(plant, gains);
  // The exogenous inputs at t_k (ex[cur]), t_k + dt/2 and t_{k+1} (ex[1 - cur]): the buffers
  // swap roles each step instead of being copied. Exactly EvalExogenous(), with the
  // disturbance's HasGust() decided once. A straight leader's state is constant but for
  // p = p_l(0) + v t (LeaderModel::Eval()'s formula): only p is computed per stage.
  const bool gust = plant.disturbance.HasGust();
  const Vec3& lp0 = plant.leader.params().position;
  const Vec3& lv0 = plant.leader.velocity0();
  auto eval_exogenous = [&](double t, Exogenous* e) {
    if constexpr (kStraight) {
      e->leader.p = lp0 + lv0 * t;
    } else {
      e->leader = plant.leader.Eval(t);
    }
    e->w = gust ? plant.disturbance.Eval(t) : plant.disturbance.constant;
  };
  Exogenous ex[2], exh;
  if constexpr (kStraight) ex[0].leader = ex[1].leader = exh.leader = plant.leader.Eval(0.0);
  int cur = 0;
  eval_exogenous(0.0, &ex[0]);
  Vec3 Rc = Vec3::Zero();
  if constexpr (kStraight) Rc = MulRc(plant.leader.rotation0(), plant.ring.center);
  const double rr = plant.ring.radius * plant.ring.radius;
  const StateBoundsFastCheck fast_check(plant.sim);
  State k1, k2, k3, k4;
  Outputs out;
  SimStatus status;
  // A non-finite or out-of-bounds initial state is never observed.
  const Termination initial = CheckState(plant.sim, ex[0].leader, x);
  if (initial != Termination::kCompleted) {
    status.termination = initial;
    status.steps = -1;
    return status;
  }
  const double h6 = dt / 6.0;
  for (long k = 0;; ++k) {
    const Exogenous& ex0 = ex[cur];
    Exogenous& ex1 = ex[1 - cur];
    const double t = static_cast<double>(k) * dt;
    LoopDerivatives<kFeedForward, kFast, kStraight, true>(plant, gains, ex0, Rc, rr, x, &k1,
                                                          &out);
    observer(Sample{k, t, ex0.leader, x, out, RingError(plant.ring, out.ring.q)});
    status.steps = k;
    status.t_end = t;
    if (k == n) break;

    eval_exogenous(t + half, &exh);
    eval_exogenous(static_cast<double>(k + 1) * dt, &ex1);
    LoopDerivatives<kFeedForward, kFast, kStraight, false>(plant, gains, exh, Rc, rr,
                                                           Axpy(x, half, k1), &k2, nullptr);
    LoopDerivatives<kFeedForward, kFast, kStraight, false>(plant, gains, exh, Rc, rr,
                                                           Axpy(x, half, k2), &k3, nullptr);
    LoopDerivatives<kFeedForward, kFast, kStraight, false>(plant, gains, ex1, Rc, rr,
                                                           Axpy(x, dt, k3), &k4, nullptr);
    x.p += h6 * (k1.p + 2.0 * k2.p + 2.0 * k3.p + k4.p);
    x.v += h6 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
    x.xi += h6 * (k1.xi + 2.0 * k2.xi + 2.0 * k3.xi + k4.xi);
    x.x1 += h6 * (k1.x1 + 2.0 * k2.x1 + 2.0 * k3.x1 + k4.x1);
    x.x2 += h6 * (k1.x2 + 2.0 * k2.x2 + 2.0 * k3.x2 + k4.x2);

    if (!fast_check.Completed(ex1.leader, x)) {
      const Termination term = CheckState(plant.sim, ex1.leader, x);
      if (term != Termination::kCompleted) {
        status.termination = term;
        break;
      }
    }
    cur = 1 - cur;
  }
  return status;
}

}  // namespace internal

/// Runs the closed loop from InitialState() to T (or divergence). The reference's
/// feed-forward (UsesFeedForward) is decided here, once: each choice has its own loop.
/// The structure (frame, switching, filter limits, cap, a straight leader) is decided here
/// too, for the loop's specialisations; the result is the same bits whichever runs.
template <class Observer>
SimStatus Simulate(const Plant& plant, const Gains& gains, Observer&& observer) {
  using internal::SimulateLoop;
  const bool fast = internal::FastLoop(plant, gains);
  if (UsesFeedForward(plant)) {
    if (fast) return SimulateLoop<true, true, false>(plant, gains, observer);
    return SimulateLoop<true, false, false>(plant, gains, observer);
  }
  if (plant.leader.params().kind == LeaderKind::kStraight) {
    if (fast) return SimulateLoop<false, true, true>(plant, gains, observer);
    return SimulateLoop<false, false, false>(plant, gains, observer);
  }
  if (fast) return SimulateLoop<false, true, false>(plant, gains, observer);
  return SimulateLoop<false, false, false>(plant, gains, observer);
}

}  // namespace ringtune
