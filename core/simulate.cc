// Simulate(): the kernel's loop (core/kernel.h) at width 1, with an observer that hands each
// sample to the caller as a Sample.
#include "ringtune/core/simulate.h"

#include <algorithm>

#include "core/kernel.h"
#include "core/lane_setup.h"

namespace ringtune {
namespace {

/// The width-1 observer: the kernel's sample, leader and state as core's types.
class SampleForwarder {
 public:
  SampleForwarder(const Plant& plant, SampleSink sink)
      : sink_(sink),
        dt_(plant.sim.dt),
        radius_(plant.ring.radius),
        gamma_(plant.leader.params().kind == LeaderKind::kSturn ? 0.0
                                                                : plant.leader.params().gamma0) {}

  void Observe(long k, const lane::SampleLanes<double>& s, const lane::LeaderLanes<double>& L) {
    using internal::ToVec3;
    LeaderState l;
    l.p = ToVec3(L.p), l.v = ToVec3(L.v), l.a = ToVec3(L.a), l.R = internal::ToMat3(L.R);
    l.gamma = gamma_;
    l.chi = L.chi;
    l.omega = Vec3(0.0, 0.0, L.wz);
    const State x = internal::ToState(s.x);
    Outputs out;
    out.ring.q = ToVec3(s.q);
    out.ring.f1 = s.f1;
    out.ring.f2 = s.f2;
    out.vref = ToVec3(s.vref), out.s = ToVec3(s.s), out.ud = ToVec3(s.ud), out.u = ToVec3(s.u);
    double radial, e;
    lane::RingChannels<double>(s.q, radius_, &radial, &e);
    sink_(Sample{k, static_cast<double>(k) * dt_, l, x, out, e});
  }

 private:
  SampleSink sink_;
  double dt_, radius_, gamma_;
};

}  // namespace

const char* TerminationName(Termination t) {
  switch (t) {
    case Termination::kCompleted:
      return "completed";
    case Termination::kNonFinite:
      return "non_finite";
    case Termination::kDistance:
      return "distance";
    case Termination::kSpeed:
      return "speed";
    case Termination::kInternal:
      return "internal";
  }
  return "?";
}

State InitialState(const Plant& plant, const Gains& gains) {
  State x;
  x.p = plant.follower.position;
  x.v = plant.follower.velocity;
  x.xi.setZero();
  x.x2.setZero();
  // x1(0) = v_ref(0): the kernel's v_ref at p_f(0) and t = 0 (it depends on p and the leader
  // only), with the feed-forward when the plant uses it.
  LaneScenario lane;
  internal::FillLaneForcing(plant, &lane);
  const LaneScenario* ptr = &lane;
  lane::LaneConst<double> c{};
  lane::BuildConst<double>(&ptr, 1, &c);
  GroupShared shared;
  internal::FillShared(plant, gains, &shared);
  lane::LeaderLanes<double> leader;
  lane::EvalLeader<double>(c, 0.0, &leader);
  leader.w[0] = leader.w[1] = leader.w[2] = 0.0;
  double xs[15] = {}, dx[15];
  internal::ToArray(x.p, xs);
  lane::SampleLanes<double> out;
  lane::LaneDerivatives<double, true, true>(shared, c, leader, xs, dx, &out);
  x.x1 = internal::ToVec3(out.vref);
  return x;
}

Termination CheckState(const SimSettings& sim, const LeaderState& leader, const State& x) {
  const bool finite = x.p.allFinite() && x.v.allFinite() && x.xi.allFinite() && x.x1.allFinite() &&
                      x.x2.allFinite();
  if (!finite) return Termination::kNonFinite;
  if ((x.p - leader.p).norm() > sim.max_distance) return Termination::kDistance;
  if ((x.v - leader.v).norm() > sim.max_speed) return Termination::kSpeed;
  const double internal = std::max(
      {x.xi.cwiseAbs().maxCoeff(), x.x1.cwiseAbs().maxCoeff(), x.x2.cwiseAbs().maxCoeff()});
  if (internal > sim.max_internal) return Termination::kInternal;
  return Termination::kCompleted;
}

SimStatus SimulateTo(const Plant& plant, const Gains& gains, SampleSink observer) {
  LaneScenario lane;
  internal::FillLane(plant, gains, &lane);
  GroupShared shared;
  internal::FillShared(plant, gains, &shared);
  const LaneScenario* ptr = &lane;
  SampleForwarder forward(plant, observer);
  LaneStatus st;
  lane::SimulateLanesComputed<double>(shared, &ptr, 1, &internal::CheckLane, forward, &st);
  SimStatus status;
  status.termination = static_cast<Termination>(st.termination);
  status.steps = st.steps;
  status.t_end = st.t_end;
  return status;
}

}  // namespace ringtune
