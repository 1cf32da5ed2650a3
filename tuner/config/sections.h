// The config's section visitors: the one place where each field's name, default and rule are
// written (after Drake's simulator_config). Each Visit() runs with a JsonReader (load.cc:
// validate while reading), a JsonWriter (load.cc: the resolved config) or both (gains.cc).
// Rules that span several fields are not here but in validate.cc, one IsValid() per spec struct.
// The sections are in sections_model.h (the simulated model), sections_batch.h (the scenario
// batch) and sections_tuner.h (tuner, compare, sanity); this header includes them all and holds
// VisitConfig, the whole config. Private to ringtune::config.
#pragma once

#include "ringtune/config/config.h"
#include "tuner/config/config_io.h"
#include "tuner/config/sections_batch.h"
#include "tuner/config/sections_model.h"
#include "tuner/config/sections_tuner.h"

namespace ringtune {

template <class A>
void VisitConfig(A* a, Config* c) {
  a->String("name", &c->name);
  a->String("description", &c->description);
  a->Object("leader", [&](auto* s) { VisitLeader(s, &c->leader); });
  a->Object("follower", [&](auto* s) { VisitFollower(s, &c->follower); });
  a->Object("ring", [&](auto* s) { VisitRing(s, &c->ring); });
  // Written to the resolved config only when on: with it off (the paper) the resolved config,
  // and so every report, has no `reference` section.
  if constexpr (A::kReading) {
    a->Object("reference", [&](auto* s) { VisitReference(s, &c->reference); });
  } else {
    if (c->reference.feedforward) {
      a->Object("reference", [&](auto* s) { VisitReference(s, &c->reference); });
    }
  }
  a->Object("controller", [&](auto* s) { VisitController(s, &c->controller); });
  a->Object("filter", [&](auto* s) { VisitFilter(s, &c->filter); });
  a->Object("disturbance", [&](auto* s) { VisitDisturbance(s, &c->disturbance); });
  a->Object("sim", [&](auto* s) { VisitSim(s, &c->sim); });
  a->Object("gains", [&](auto* s) { VisitGains(s, &c->gains); });
  a->Object("metrics", [&](auto* s) { VisitMetrics(s, &c->metrics); });
  // Explicit scenarios start from the top-level (base) scenario's values.
  ScenarioSpec base;
  base.name = "";
  base.leader = c->leader;
  base.follower = c->follower;
  base.disturbance = c->disturbance;
  base.ring_radius = c->ring.radius;
  base.ubar = c->controller.ubar;
  a->Object("scenarios", [&](auto* s) { VisitScenarios(s, &c->scenarios, base); });
  a->Object("aggregation", [&](auto* s) { VisitAggregation(s, &c->aggregation); });
  a->Object("tuner", [&](auto* s) { VisitTuner(s, &c->tuner); });
  a->Object("compare", [&](auto* s) { VisitCompare(s, &c->compare); });
  a->Object("sanity", [&](auto* s) { VisitSanity(s, &c->sanity); });
}


}  // namespace ringtune
