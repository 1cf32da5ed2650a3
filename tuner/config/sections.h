// The config's section visitors: the one place where each field's name, default and rule are
// written (after Drake's simulator_config). Each Visit() runs with a JsonReader (load.cc:
// validate while reading), a JsonWriter (load.cc: the resolved config) or both (gains.cc).
// Rules that span several fields are not here but in validate.cc, one IsValid() per spec struct.
// Private to ringtune::config.
#pragma once

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "ringtune/config/config.h"
#include "tuner/config/config_io.h"

namespace ringtune {

// ---------------------------------------------------------------------------------------------
// Section visitors: the one place where each field's name, default and rule are written.
// Units are in the struct definitions (core/model.h, core/leader.h, core/ring.h, config.h).

template <class A>
void VisitLeader(A* a, LeaderParams* p) {
  a->Enum("kind", &p->kind,
          {{"straight", LeaderKind::kStraight},
           {"sturn", LeaderKind::kSturn},
           {"turn", LeaderKind::kTurn}});
  a->Vector3("position", &p->position);
  a->Number("speed", &p->speed, Rule::NonNegative());
  a->Number("chi0", &p->chi0, Rule::Closed(-2 * M_PI, 2 * M_PI));
  // Kind-specific fields are only accepted for their kind, so a misplaced one is reported.
  if constexpr (A::kReading) {
    const std::string kind = LeaderKindName(p->kind);
    auto only = [&](const char* key, LeaderKind k) {
      if (p->kind != k && a->Has(key)) {
        a->Fail(key, std::string("applies to leader kind ") + LeaderKindName(k) +
                         " only, not to " + kind);
      }
    };
    only("amplitude", LeaderKind::kSturn);
    only("period", LeaderKind::kSturn);
    only("turn_rate", LeaderKind::kTurn);
    if (p->kind == LeaderKind::kSturn && a->Has("gamma0")) {
      // gamma0 = 0 is what an S-turn flies anyway, so `--set leader.kind=sturn` works on a
      // config that writes "gamma0": 0 for its straight leader.
      double gamma0 = 0.0;
      a->Number("gamma0", &gamma0, Rule::Closed(-1.5, 1.5));
      if (gamma0 != 0.0) {
        a->Fail("gamma0", "does not apply to leader kind sturn (it flies level, gamma = 0)");
      }
    }
  }
  if (p->kind != LeaderKind::kSturn) a->Number("gamma0", &p->gamma0, Rule::Closed(-1.5, 1.5));
  if (p->kind == LeaderKind::kSturn) {
    a->Number("amplitude", &p->amplitude, Rule::Closed(-M_PI, M_PI));
    a->Number("period", &p->period, Rule::Positive());
  }
  if (p->kind == LeaderKind::kTurn) a->Number("turn_rate", &p->turn_rate, Rule::Closed(-10, 10));
}

template <class A>
void VisitFollower(A* a, FollowerSpec* f) {
  if constexpr (A::kReading) {
    // Exactly one of position / offset; the default is the paper's position.
    const bool pos = a->Has("position"), off = a->Has("offset");
    if (pos && off) a->Fail("offset", "give either position or offset, not both");
    if (off) f->has_position = false, f->has_offset = true;
    if (pos) f->has_position = true, f->has_offset = false;
  }
  if (f->has_position) a->Vector3("position", &f->position);
  if (f->has_offset) a->Vector3("offset", &f->offset);
  a->Number("speed", &f->speed, Rule::NonNegative());
  a->Number("heading_error", &f->heading_error, Rule::Closed(-M_PI, M_PI));
  a->Number("climb_error", &f->climb_error, Rule::Closed(-1.5, 1.5));
}

template <class A>
void VisitRing(A* a, RingParams* r) {
  a->Number("radius", &r->radius, Rule::Positive());
  a->Vector3("center", &r->center);
  a->Enum("frame", &r->frame, {{"inertial", RingFrame::kInertial}, {"leader", RingFrame::kLeader}});
}

template <class A>
void VisitReference(A* a, ReferenceParams* r) {
  a->Bool("feedforward", &r->feedforward);
}

template <class A>
void VisitController(A* a, ControllerParams* c) {
  a->Vector3("ubar", &c->ubar, Rule::Positive());
  a->Enum("switching", &c->switching, {{"tanh", Switching::kTanh}, {"sign", Switching::kSign}});
  a->Number("beta", &c->beta, Rule::Positive());
}

template <class A>
void VisitFilter(A* a, FilterParams* f) {
  a->Number("wn", &f->wn, Rule::Positive());
  a->Number("zeta", &f->zeta, Rule::Positive());
  a->Number("magnitude_limit", &f->magnitude_limit, Rule::PositiveOrNone());
  a->Number("rate_limit", &f->rate_limit, Rule::PositiveOrNone());
}

template <class A>
void VisitDisturbance(A* a, Disturbance* d) {
  a->Vector3("constant", &d->constant);
  a->Vector3("gust_amplitude", &d->gust_amplitude, Rule::NonNegative());
  a->Vector3("gust_frequency", &d->gust_frequency, Rule::NonNegative());
  a->Vector3("gust_phase", &d->gust_phase);
}

template <class A>
void VisitSim(A* a, SimSettings* s) {
  a->Number("dt", &s->dt, Rule::Positive());
  a->Number("T", &s->T, Rule::Positive());
  a->Number("max_distance", &s->max_distance, Rule::Positive());
  a->Number("max_speed", &s->max_speed, Rule::Positive());
  a->Number("max_internal", &s->max_internal, Rule::Positive());
}

template <class A>
void VisitGains(A* a, Gains* g) {
  a->Number("mu1", &g->mu1, Rule::Positive());
  a->Number("mu2", &g->mu2, Rule::NonNegative());
  a->Number("k", &g->k, Rule::Positive());
  a->Number("k2", &g->k2, Rule::Positive());
  a->Number("k3", &g->k3, Rule::NonNegative());
  a->Number("vref_max", &g->vref_max, Rule::PositiveOrNone());
}

template <class A>
void VisitMetrics(A* a, MetricsSpec* m) {
  a->Number("settle_tol", &m->settle_tol, Rule::PositiveOrNone());
}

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

inline const char* GainNameImpl(int i) {
  static const char* const kNames[kNumGains] = {"mu1", "mu2", "k", "k2", "k3", "vref_max"};
  return kNames[i];
}

/// The rule of gain i, as in VisitGains (a fixed gain obeys it too).
inline Rule GainRule(int i) {
  switch (i) {
    case 1: case 4: return Rule::NonNegative();  // mu2, k3
    case 5: return Rule::PositiveOrNone();       // vref_max
    default: return Rule::Positive();            // mu1, k, k2
  }
}

template <class A>
void VisitStringList(A* a, const std::string& key, std::vector<std::string>* list) {
  if constexpr (A::kReading) {
    const nlohmann::json* v = a->Raw(key);
    if (v == nullptr) return;
    if (!v->is_array() || v->empty()) a->Fail(key, Show(*v) + " must be a non-empty array of names");
    std::vector<std::string> out;
    for (size_t i = 0; i < v->size(); ++i) {
      if (!(*v)[i].is_string()) {
        throw ConfigError(a->PathOf(key) + "[" + std::to_string(i) + "]: " + Show((*v)[i]) +
                          " must be a string");
      }
      out.push_back((*v)[i].get<std::string>());
    }
    *list = out;
  } else {
    a->Raw(key, nlohmann::json(*list));
  }
}

/// tuner.drivers: a non-empty array of driver names, held as DriverKind.
template <class A>
void VisitDrivers(A* a, std::vector<DriverKind>* drivers) {
  std::vector<std::string> names;
  if constexpr (A::kReading) {
    if (!a->Has("drivers")) return;
    VisitStringList(a, "drivers", &names);
    std::vector<DriverKind> out;
    for (size_t i = 0; i < names.size(); ++i) {
      DriverKind kind;
      if (!ParseDriverKind(names[i], &kind)) {
        const std::string hint = DidYouMean(names[i], {"nlopt", "ceres"});
        throw ConfigError("tuner.drivers[" + std::to_string(i) + "]: \"" + names[i] +
                          "\" must be one of nlopt, ceres" +
                          (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
      }
      out.push_back(kind);
    }
    *drivers = out;
  } else {
    for (DriverKind d : *drivers) names.push_back(DriverName(d));
    VisitStringList(a, "drivers", &names);
  }
}

/// Rejects a metric name that is not in the registry, with a suggestion.
/// A tuner objective or constraint: a registry metric or settled_fraction.
inline void CheckTunerMetricName(const std::string& path, const std::string& name) {
  if (TunerMetricIndex(name) >= 0) return;
  std::vector<std::string> names = MetricNames();
  names.push_back(kSettledFractionName);
  const std::string hint = DidYouMean(name, names);
  throw ConfigError(path + ": \"" + name + "\" is not a metric" +
                    (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
}

inline void CheckMetricName(const std::string& path, const std::string& name) {
  if (MetricIndex(name) >= 0) return;
  const std::string hint = DidYouMean(name, MetricNames());
  throw ConfigError(path + ": \"" + name + "\" is not a metric" +
                    (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
}

/// {"metric": NAME, "max": X}: an upper bound on an aggregated metric (both required).
template <class A>
void VisitBound(A* c, ConstraintSpec* cs) {
  if constexpr (A::kReading) {
    if (!c->Has("metric")) c->Fail("metric", "missing required field");
    if (!c->Has("max")) c->Fail("max", "missing required field");
  }
  c->String("metric", &cs->metric);
  c->Number("max", &cs->max, Rule::NonNegative());
}

/// A tuner constraint: {"metric": NAME, "max": X} and/or {"min": Y}, on any tuner metric
/// (the registry's, or settled_fraction).
template <class A>
void VisitConstraint(A* c, ConstraintSpec* cs) {
  if constexpr (A::kReading) {
    if (!c->Has("metric")) c->Fail("metric", "missing required field");
    cs->has_max = c->Has("max");
    cs->has_min = c->Has("min");
    if (!cs->has_max && !cs->has_min) c->Fail("max", "missing required field");
  }
  c->String("metric", &cs->metric);
  if (cs->has_min) c->Number("min", &cs->min, Rule::NonNegative());
  if (cs->has_max) c->Number("max", &cs->max, Rule::NonNegative());
}

template <class A>
void VisitTuner(A* a, TunerSpec* t) {
  a->Object("bounds", [&](auto* b) {
    for (int i = 0; i < kNumGains; ++i) {
      const std::string name = GainNameImpl(i);
      if constexpr (A::kReading) {
        if (!b->Has(name)) continue;
      } else {
        if (!t->has_bounds[i]) continue;
      }
      b->Object(name, [&](auto* g) {
        GainBounds& gb = t->bounds[i];
        if constexpr (A::kReading) {
          for (const char* key : {"min", "max"}) {
            if (!g->Has(key)) g->Fail(key, "missing required field (bounds need both min and max)");
          }
        }
        g->Number("min", &gb.min, Rule::NonNegative());
        g->Number("max", &gb.max, Rule::NonNegative());
        g->Bool("log", &gb.log);
      });
      if constexpr (A::kReading) t->has_bounds[i] = true;
    }
  });
  a->Object("fixed", [&](auto* f) {
    for (int i = 0; i < kNumGains; ++i) {
      const std::string name = GainNameImpl(i);
      if constexpr (A::kReading) {
        if (!f->Has(name)) continue;
        f->Number(name, &t->fixed[i], GainRule(i));
        t->is_fixed[i] = true;
      } else {
        if (t->is_fixed[i]) f->Number(name, &t->fixed[i], Rule::PositiveOrNone());
      }
    }
  });
  a->Object("baseline", [&](auto* b) { VisitGains(b, &t->baseline); });
  VisitStringList(a, "objectives", &t->objectives);
  a->ObjectArray("constraints", &t->constraints, ConstraintSpec{},
                 [](auto* c, ConstraintSpec* cs) { VisitConstraint(c, cs); });
  VisitDrivers(a, &t->drivers);
  a->Object("nlopt", [&](auto* n) {
    NloptSpec& s = t->nlopt;
    n->String("algorithm", &s.algorithm);
    n->String("local_algorithm", &s.local_algorithm);
    n->Integer("maxeval", &s.maxeval, Rule::Count(0, 1e9));
    n->Number("maxtime", &s.maxtime, Rule::NonNegative());
    n->Number("ftol_rel", &s.ftol_rel, Rule::NonNegative());
    n->Number("xtol_rel", &s.xtol_rel, Rule::NonNegative());
    n->Integer("starts", &s.starts, Rule::Count(1, 1000));
    n->Integer("population", &s.population, Rule::Count(0, 100000));
  });
  a->Object("scalarization", [&](auto* s) {
    s->Integer("divisions", &t->scalarization.divisions, Rule::Count(1, 50));
    s->Number("rho", &t->scalarization.rho, Rule::Closed(0.0, 1.0));
    s->Number("centroid_pull", &t->scalarization.centroid_pull, Rule::Closed(0.0, 1.0));
  });
  a->Object("ceres", [&](auto* c) {
    CeresSpec& s = t->ceres;
    c->Bool("enabled", &s.enabled);
    c->Integer("max_iterations", &s.max_iterations, Rule::Count(1, 10000));
    c->Number("decay_time", &s.decay_time, Rule::Positive());
    c->Number("sample_every", &s.sample_every, Rule::Positive());
    c->Number("weight_tracking", &s.weight_tracking, Rule::NonNegative());
    c->Number("weight_saturation", &s.weight_saturation, Rule::NonNegative());
    c->Number("weight_f2", &s.weight_f2, Rule::NonNegative());
    c->Number("relative_step", &s.relative_step, Rule::OpenClosed(0.0, 0.5));
  });
  a->Number("initial_design", &t->initial_design, Rule::Closed(0.0, 0.9));
  a->Integer("initial_design_per_gain", &t->initial_design_per_gain, Rule::Count(0, 1000));
  a->Number("refine", &t->refine, Rule::Closed(0.0, 0.9));
  a->Integer("budget", &t->budget, Rule::Count(1, 1e9));
  a->Integer("seed", &t->seed, Rule::Count(0, 9007199254740992.0));
  a->Number("progress_every", &t->progress_every, Rule::Positive());
}

inline const std::vector<std::pair<const char*, CompareFamily>> kCompareFamilies = {
    {"gradient", CompareFamily::kGradient},
    {"damped", CompareFamily::kDamped},
    {"damped_ff", CompareFamily::kDampedFf},
    {"gradient_ff", CompareFamily::kGradientFf}};

template <class A>
void VisitCompare(A* a, CompareSpec* c) {
  // The resolved config writes the families only when they are not the default, so that a
  // default comparison's report is the same as before the key existed.
  if constexpr (A::kReading) {
    a->EnumList("families", &c->families, kCompareFamilies);
  } else {
    if (c->families != CompareSpec{}.families) a->EnumList("families", &c->families, kCompareFamilies);
  }
  a->Object("gradient", [&](auto* g) { VisitGains(g, &c->gradient); });
  a->Object("damped", [&](auto* g) { VisitGains(g, &c->damped); });
  a->Object("gradient_vref_max", [&](auto* b) {
    b->Number("min", &c->gradient_vref_max.min, Rule::Positive());
    b->Number("max", &c->gradient_vref_max.max, Rule::Positive());
    b->Bool("log", &c->gradient_vref_max.log);
  });
}

template <class A>
void VisitSanity(A* a, SanitySpec* s) {
  a->ObjectArray("thresholds", &s->thresholds, ConstraintSpec{},
                 [](auto* c, ConstraintSpec* cs) {
                   VisitBound(c, cs);
                   if constexpr (std::remove_pointer_t<decltype(c)>::kReading) {
                     CheckMetricName(c->PathOf("metric"), cs->metric);
                   }
                 });
  a->Bool("no_worse_than_baseline", &s->no_worse_than_baseline);
  a->Number("max_wall_time_s", &s->max_wall_time_s, Rule::Positive());
  // The two keys below are written to the resolved config only when they are not the
  // default, so that every report of a config without them is what it was before they existed.
  const SanitySpec defaults;
  constexpr bool reading = A::kReading;
  if (reading || s->on_max_wall_time != defaults.on_max_wall_time) {
    a->Enum("on_max_wall_time", &s->on_max_wall_time,
            {{"fail", SanitySpec::OnWallTime::kFail}, {"warn", SanitySpec::OnWallTime::kWarn}});
  }
  if (reading || s->min_improvement != defaults.min_improvement) {
    a->Number("min_improvement", &s->min_improvement, Rule::NonNegative());
  }
}

template <class A>
void VisitConfig(A* a, Config* c) {
  a->String("name", &c->name);
  a->String("description", &c->description);
  a->Object("leader", [&](auto* s) { VisitLeader(s, &c->leader); });
  a->Object("follower", [&](auto* s) { VisitFollower(s, &c->follower); });
  a->Object("ring", [&](auto* s) { VisitRing(s, &c->ring); });
  // Written to the resolved config only when on: with it off (the paper) the resolved config,
  // and so every report, is what it was before the section existed.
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
