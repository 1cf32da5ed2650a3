// The config's section visitors of the search and its checks: tuner (bounds, fixed gains,
// objectives, constraints, drivers, NLopt, scalarisation, Ceres, budget), compare and sanity.
// Included through sections.h. Private to ringtune::config.
#pragma once

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "ringtune/config/config.h"
#include "tuner/config/config_io.h"
#include "tuner/config/sections_model.h"

namespace ringtune {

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
  // default comparison's report does not carry the key.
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
  // default, so that the report of a config without them does not carry them either.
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

}  // namespace ringtune
