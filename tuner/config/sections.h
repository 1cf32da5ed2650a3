// The config's section visitors: the one place where each field's name, default and rule are
// written (after Drake's simulator_config). Each Visit() runs with a JsonReader (load.cc:
// validate while reading), a JsonWriter (load.cc: the resolved config) or both (gains.cc), and
// with a SchemaWriter (schema.cc: schemas/config.schema.json and docs/config.md).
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
  a->String("name", &c->name, {}, {"", "names the results file", "", "the file's stem"});
  a->String("description", &c->description, {}, {"", "free text"});
  a->Object("leader", [&](auto* s) { VisitLeader(s, &c->leader); },
            {"", "The leader, the vehicle whose ring the follower flies to"});
  a->Object("follower", [&](auto* s) { VisitFollower(s, &c->follower); },
            {"", "The follower, the vehicle under control, at t = 0"});
  a->Object("ring", [&](auto* s) { VisitRing(s, &c->ring); },
            {"", "The ring, the follower's target, fixed to the leader"});
  const KeyDoc reference{"", "The desired velocity's reference: the paper's (11), or with the "
                             "feed-forward of the ring's own motion. The resolved config has this "
                             "section only when it is on"};
  // Written to the resolved config only when on: with it off (the paper) the resolved config,
  // and so every report, has no `reference` section.
  if constexpr (A::kReading || A::kSchema) {
    a->Object("reference", [&](auto* s) { VisitReference(s, &c->reference); }, reference);
  } else {
    if (c->reference.feedforward) {
      a->Object("reference", [&](auto* s) { VisitReference(s, &c->reference); }, reference);
    }
  }
  a->Object("controller", [&](auto* s) { VisitController(s, &c->controller); },
            {"", "The sliding-mode controller's limits and switching term (model.md (20))"});
  a->Object("filter", [&](auto* s) { VisitFilter(s, &c->filter); },
            {"", "The command filter of v_ref (model.md)"});
  a->Object("disturbance", [&](auto* s) { VisitDisturbance(s, &c->disturbance); },
            {"", "The disturbance acceleration on the follower, per axis"});
  a->Object("sim", [&](auto* s) { VisitSim(s, &c->sim); },
            {"", "The simulation: the RK4 step, the horizon and the divergence bounds"});
  a->Object("gains", [&](auto* s) { VisitGains(s, &c->gains); },
            {"", "The controller's gains, which `evaluate` and `simulate` run and `tune` "
                 "searches (its start is `tuner.baseline`)"});
  a->Object("metrics", [&](auto* s) { VisitMetrics(s, &c->metrics); },
            {"", "The metrics' settings (model.md)"});
  // Explicit scenarios start from the top-level (base) scenario's values.
  ScenarioSpec base;
  base.name = "";
  base.leader = c->leader;
  base.follower = c->follower;
  base.disturbance = c->disturbance;
  base.ring_radius = c->ring.radius;
  base.ubar = c->controller.ubar;
  a->Object("scenarios", [&](auto* s) { VisitScenarios(s, &c->scenarios, base); },
            {"", "The batch every evaluation runs: the base scenario (the top level's leader, "
                 "follower, disturbance, ring radius and ubar), then the explicit scenarios, "
                 "then each generator's, in order",
             "The batch is not empty, and holds at most 100000 scenarios"});
  a->Object("aggregation", [&](auto* s) { VisitAggregation(s, &c->aggregation); },
            {"", "How each metric is reduced over the batch"});
  a->Object("tuner", [&](auto* s) { VisitTuner(s, &c->tuner); },
            {"", "The search of `tune` and `sanity` (tuning.md)",
             "At least one gain is searched"});
  a->Object("compare", [&](auto* s) { VisitCompare(s, &c->compare); },
            {"", "The families `ringtune compare` tunes and puts side by side"});
  a->Object("sanity", [&](auto* s) { VisitSanity(s, &c->sanity); },
            {"", "What `ringtune sanity` requires of the tuned front"});
}


}  // namespace ringtune
