#include "ringtune/eval/plant.h"

#include <cmath>

namespace ringtune {

FollowerInit ResolveFollower(const FollowerSpec& spec, const LeaderModel& leader) {
  const LeaderState l0 = leader.Eval(0.0);
  FollowerInit init;
  init.position = spec.has_offset ? Vec3(l0.p + l0.R * spec.offset) : spec.position;
  init.velocity =
      spec.speed * LeaderRotation(l0.gamma + spec.climb_error, l0.chi + spec.heading_error).col(0);
  return init;
}

ScenarioSpec BaseScenario(const Config& config) {
  ScenarioSpec s;
  s.name = "base";
  s.leader = config.leader;
  s.follower = config.follower;
  s.disturbance = config.disturbance;
  s.ring_radius = config.ring.radius;
  s.ubar = config.controller.ubar;
  return s;
}

Plant MakePlant(const Config& config, const ScenarioSpec& scenario) {
  Plant p;
  p.leader = LeaderModel(scenario.leader);
  p.ring = config.ring;
  p.ring.radius = scenario.ring_radius;
  p.reference = config.reference;
  p.controller = config.controller;
  p.controller.ubar = scenario.ubar;
  p.filter = config.filter;
  p.disturbance = scenario.disturbance;
  p.follower = ResolveFollower(scenario.follower, p.leader);
  p.sim = config.sim;
  return p;
}

double SettleTolerance(const Config& config, double ring_radius) {
  return std::isfinite(config.metrics.settle_tol) ? config.metrics.settle_tol
                                                  : 0.05 * ring_radius;
}

}  // namespace ringtune
