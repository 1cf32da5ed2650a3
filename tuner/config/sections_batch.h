// The config's section visitors of the scenario batch: explicit scenarios, generators and the
// aggregation over the batch. Included through sections.h. Private to ringtune::config.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "ringtune/config/config.h"
#include "tuner/config/config_io.h"
#include "tuner/config/sections_model.h"

namespace ringtune {

inline const std::vector<std::pair<const char*, LeaderKind>> kLeaderKinds = {
    {"straight", LeaderKind::kStraight}, {"sturn", LeaderKind::kSturn}, {"turn", LeaderKind::kTurn}};

template <class A>
void VisitScenario(A* a, ScenarioSpec* s) {
  a->String("name", &s->name, {},
            {"", "the scenario's name in reports", "", "explicit-INDEX"});
  a->Object("leader", [&](auto* sub) { VisitLeader(sub, &s->leader); },
            {"", "the scenario's leader, as the top level's `leader`"});
  a->Object("follower", [&](auto* sub) { VisitFollower(sub, &s->follower); },
            {"", "the scenario's follower, as the top level's `follower`"});
  a->Object("disturbance", [&](auto* sub) { VisitDisturbance(sub, &s->disturbance); },
            {"", "the scenario's disturbance, as the top level's `disturbance`"});
  a->Number("ring_radius", &s->ring_radius, Rule::Positive(), {"m", "the scenario's Rr"});
  a->Vector3("ubar", &s->ubar, Rule::Positive(), {"m/s²", "the scenario's ubar"});
}

template <class A>
void VisitGenerator(A* a, GeneratorSpec* g) {
  a->String("name", &g->name, {}, {"", "the generator's name; its scenarios are NAME-INDEX"});
  a->Integer("count", &g->count, Rule::Count(1, 100000),
             {"", "how many scenarios it draws", "all scenarios together at most 100000"});
  a->Integer("seed", &g->seed, Rule::Count(0, 9007199254740992.0),
             {"", "the seed of its counter-based draws (scenario i is the same whatever the "
                  "count)"});
  a->Object("follower", [&](auto* f) {
    f->Interval3("offset", &g->offset, Rule::Any(), {"m", "p_f(0) − p_l(0), in the leader frame"});
    f->Interval("speed", &g->speed, Rule::NonNegative(), {"m/s", "the follower's initial speed"});
    f->Interval("heading_error", &g->heading_error, Rule::Closed(-M_PI, M_PI),
                {"rad", "added to the leader's chi(0)"});
  }, {"", "the follower's draws"});
  a->Object("leader", [&](auto* l) {
    l->EnumList("kinds", &g->kinds, kLeaderKinds, ListRule{},
                {"", "the leader kinds, drawn uniformly from the list"});
    l->Interval("speed", &g->leader_speed, Rule::NonNegative(), {"m/s", "the leader's speed"});
    l->Interval("chi0", &g->chi0, Rule::Closed(-2 * M_PI, 2 * M_PI),
                {"rad", "the leader's initial course"});
    l->Interval("amplitude", &g->amplitude, Rule::Closed(-M_PI, M_PI),
                {"rad", "the S-turn's amplitude (kind `sturn`)"});
    l->Interval("period", &g->period, Rule::Positive(),
                {"s", "the S-turn's period (kind `sturn`)"});
    l->Interval("turn_rate", &g->turn_rate, Rule::Closed(-10, 10),
                {"rad/s", "the turn's course rate (kind `turn`)"});
  }, {"", "the leader's draws"});
  a->Object("wind", [&](auto* w) {
    w->Interval3("constant", &g->wind, Rule::Any(),
                 {"m/s²", "the constant disturbance acceleration"});
    w->Interval3("gust_amplitude", &g->gust_amplitude, Rule::NonNegative(),
                 {"m/s²", "the gusts' amplitudes"});
    w->Interval("gust_frequency", &g->gust_frequency, Rule::NonNegative(),
                {"Hz", "the gusts' frequency, drawn per axis; the gusts' phases are drawn in "
                       "[0, 2π)"});
  }, {"", "the disturbance's draws"});
  if constexpr (A::kReading || A::kSchema) {
    a->Interval("ring_radius", &g->ring_radius, Rule::Positive(),
                {"m", "the scenarios' Rr", "", "— (the base scenario's)"});
    a->Interval3("ubar", &g->ubar, Rule::Positive(),
                 {"m/s²", "the scenarios' ubar", "", "— (the base scenario's)"});
  } else {
    if (g->ring_radius.lo > 0) a->Interval("ring_radius", &g->ring_radius);
    if (g->ubar.lo[0] > 0) a->Interval3("ubar", &g->ubar);
  }
}

template <class A>
void VisitScenarios(A* a, ScenariosSpec* s, const ScenarioSpec& base) {
  a->Bool("include_base", &s->include_base, {"", "the top-level scenario is scenario 0"});
  a->ObjectArray("explicit", &s->explicit_list, base,
                 [](auto* sub, ScenarioSpec* sc) { VisitScenario(sub, sc); },
                 {"", "scenarios given in full; each key defaults to the top level's value",
                  "", "", "the top level's"});
  a->ObjectArray("generators", &s->generators, GeneratorSpec{},
                 [](auto* sub, GeneratorSpec* g) { VisitGenerator(sub, g); },
                 {"", "Monte Carlo generators: each key is a number (fixed) or an interval "
                      "[min, max], a vector key a box {\"min\": [x, y, z], \"max\": [x, y, z]}, "
                      "drawn uniformly"});
}

template <class A>
void VisitAggregation(A* a, AggregationSpec* s) {
  auto one = [&](const std::string& key, Aggregation* agg) {
    const StringRule rule{{}, "^(mean|max|cvar:[0-9.eE+-]+)$"};
    const KeyDoc doc =
        key == "default"
            ? KeyDoc{"", "how a metric is reduced over the batch: the mean, the worst case, or the "
                         "mean of the worst ⌈ALPHA n⌉ values",
                     "`mean`, `max` or `cvar:ALPHA` with 0 < ALPHA <= 1"}
            : KeyDoc{"", "the aggregation of " + key, "as `aggregation.default`",
                     "`aggregation.default`"};
    if constexpr (A::kReading) {
      std::string text;
      a->String(key, &text, rule, doc);
      if (text.empty() && !a->Has(key)) return;
      std::string error;
      if (!ParseAggregation(text, agg, &error)) a->Fail(key, error);
    } else {
      std::string text = AggregationName(*agg);
      a->String(key, &text, rule, doc);
    }
  };
  one("default", &s->fallback);
  if constexpr (A::kReading) s->per_metric.assign(kNumMetrics, s->fallback);
  for (int i = 0; i < kNumMetrics; ++i) one(MetricNames()[i], &s->per_metric[i]);
}

}  // namespace ringtune
