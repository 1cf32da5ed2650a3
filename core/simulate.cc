#include "ringtune/core/simulate.h"

#include <algorithm>

namespace ringtune {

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
  RingResidual r;
  x.x1 = ReferenceAt(plant, gains, plant.leader.Eval(0.0), x.p, &r);
  x.x2.setZero();
  return x;
}

Termination CheckState(const SimSettings& sim, const LeaderState& leader, const State& x) {
  const bool finite = x.p.allFinite() && x.v.allFinite() && x.xi.allFinite() &&
                      x.x1.allFinite() && x.x2.allFinite();
  if (!finite) return Termination::kNonFinite;
  if ((x.p - leader.p).norm() > sim.max_distance) return Termination::kDistance;
  if ((x.v - leader.v).norm() > sim.max_speed) return Termination::kSpeed;
  const double internal = std::max({x.xi.cwiseAbs().maxCoeff(), x.x1.cwiseAbs().maxCoeff(),
                                    x.x2.cwiseAbs().maxCoeff()});
  if (internal > sim.max_internal) return Termination::kInternal;
  return Termination::kCompleted;
}

}  // namespace ringtune
