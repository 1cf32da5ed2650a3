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
  a->String("name", &s->name);
  a->Object("leader", [&](auto* sub) { VisitLeader(sub, &s->leader); });
  a->Object("follower", [&](auto* sub) { VisitFollower(sub, &s->follower); });
  a->Object("disturbance", [&](auto* sub) { VisitDisturbance(sub, &s->disturbance); });
  a->Number("ring_radius", &s->ring_radius, Rule::Positive());
  a->Vector3("ubar", &s->ubar, Rule::Positive());
}

template <class A>
void VisitGenerator(A* a, GeneratorSpec* g) {
  a->String("name", &g->name);
  a->Integer("count", &g->count, Rule::Count(1, 100000));
  a->Integer("seed", &g->seed, Rule::Count(0, 9007199254740992.0));
  a->Object("follower", [&](auto* f) {
    f->Interval3("offset", &g->offset);
    f->Interval("speed", &g->speed, Rule::NonNegative());
    f->Interval("heading_error", &g->heading_error, Rule::Closed(-M_PI, M_PI));
  });
  a->Object("leader", [&](auto* l) {
    l->EnumList("kinds", &g->kinds, kLeaderKinds);
    l->Interval("speed", &g->leader_speed, Rule::NonNegative());
    l->Interval("chi0", &g->chi0, Rule::Closed(-2 * M_PI, 2 * M_PI));
    l->Interval("amplitude", &g->amplitude, Rule::Closed(-M_PI, M_PI));
    l->Interval("period", &g->period, Rule::Positive());
    l->Interval("turn_rate", &g->turn_rate, Rule::Closed(-10, 10));
  });
  a->Object("wind", [&](auto* w) {
    w->Interval3("constant", &g->wind);
    w->Interval3("gust_amplitude", &g->gust_amplitude, Rule::NonNegative());
    w->Interval("gust_frequency", &g->gust_frequency, Rule::NonNegative());
  });
  if constexpr (A::kReading) {
    a->Interval("ring_radius", &g->ring_radius, Rule::Positive());
    a->Interval3("ubar", &g->ubar, Rule::Positive());
  } else {
    if (g->ring_radius.lo > 0) a->Interval("ring_radius", &g->ring_radius);
    if (g->ubar.lo[0] > 0) a->Interval3("ubar", &g->ubar);
  }
}

template <class A>
void VisitScenarios(A* a, ScenariosSpec* s, const ScenarioSpec& base) {
  a->Bool("include_base", &s->include_base);
  a->ObjectArray("explicit", &s->explicit_list, base,
                 [](auto* sub, ScenarioSpec* sc) { VisitScenario(sub, sc); });
  a->ObjectArray("generators", &s->generators, GeneratorSpec{},
                 [](auto* sub, GeneratorSpec* g) { VisitGenerator(sub, g); });
}

template <class A>
void VisitAggregation(A* a, AggregationSpec* s) {
  auto one = [&](const std::string& key, Aggregation* agg) {
    if constexpr (A::kReading) {
      std::string text;
      a->String(key, &text);
      if (text.empty() && !a->Has(key)) return;
      std::string error;
      if (!ParseAggregation(text, agg, &error)) a->Fail(key, error);
    } else {
      std::string text = AggregationName(*agg);
      a->String(key, &text);
    }
  };
  one("default", &s->fallback);
  if constexpr (A::kReading) s->per_metric.assign(kNumMetrics, s->fallback);
  for (int i = 0; i < kNumMetrics; ++i) one(MetricNames()[i], &s->per_metric[i]);
}

}  // namespace ringtune
