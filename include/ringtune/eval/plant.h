/// \file
/// From a config's scenario to the Plant the simulator runs.
#pragma once

#include "ringtune/config/config.h"
#include "ringtune/core/model.h"

namespace ringtune {

/// Resolves a FollowerSpec against the leader's state at t = 0:
/// v_f(0) = speed * Rz(chi0 + heading_error) Ry(gamma0 + climb_error) e1.
FollowerInit ResolveFollower(const FollowerSpec& spec, const LeaderModel& leader);

/// The base scenario of a config (its top-level leader, follower, disturbance, ring, ubar).
ScenarioSpec BaseScenario(const Config& config);

/// The Plant of one scenario under a config's fixed structure (ring centre and frame,
/// controller switching, filter, sim settings).
Plant MakePlant(const Config& config, const ScenarioSpec& scenario);

/// The effective settling tolerance of a config, m.
double SettleTolerance(const Config& config, double ring_radius);

}  // namespace ringtune
