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

/// The names of the derivative-free NLopt algorithms (NloptAlgorithmNames() but LD_ and GD_),
/// all of them (`local`: false) or the local ones (LN_).
inline std::vector<std::string> DerivativeFreeNloptNames(bool local) {
  std::vector<std::string> out;
  for (const std::string& n : NloptAlgorithmNames()) {
    if (n.rfind("LD_", 0) == 0 || n.rfind("GD_", 0) == 0) continue;
    if (local && n.rfind("LN_", 0) != 0) continue;
    out.push_back(n);
  }
  return out;
}

/// The metrics a tuner objective or constraint may name: the registry's and settled_fraction.
inline std::vector<std::string> TunerMetricNames() {
  std::vector<std::string> names = MetricNames();
  names.push_back(kSettledFractionName);
  return names;
}

/// tuner.drivers: a non-empty array of driver names, held as DriverKind.
template <class A>
void VisitDrivers(A* a, std::vector<DriverKind>* drivers) {
  std::vector<std::string> names;
  const StringRule rule{{"nlopt", "ceres"}, ""};
  const KeyDoc doc{"", "the optimisers, in their order: Ceres after NLopt polishes the knee "
                       "after the front refinement, Ceres first runs right after the design "
                       "(tuning.md)"};
  if constexpr (A::kReading) {
    if (!a->Has("drivers")) return;
    a->StringList("drivers", &names, rule, ListRule{}, doc);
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
    a->StringList("drivers", &names, rule, ListRule{}, doc);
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
  c->Require("metric", "missing required field");
  c->Require("max", "missing required field");
  c->String("metric", &cs->metric, StringRule{MetricNames(), ""},
            {"", "an aggregated metric (model.md)", "one of `tuner.objectives`", "— (required)"});
  c->Number("max", &cs->max, Rule::NonNegative(),
            {"the metric's", "the bound the metric must meet", "", "— (required)"});
}

/// A tuner constraint: {"metric": NAME, "max": X} and/or {"min": Y}, on any tuner metric
/// (the registry's, or settled_fraction).
template <class A>
void VisitConstraint(A* c, ConstraintSpec* cs) {
  c->Require("metric", "missing required field");
  c->RequireAny({"min", "max"}, "max", "missing required field");
  if constexpr (A::kReading) {
    cs->has_max = c->Has("max");
    cs->has_min = c->Has("min");
  }
  c->String("metric", &cs->metric, StringRule{TunerMetricNames(), ""},
            {"", "an aggregated metric (model.md) or `settled_fraction`", "each metric once",
             "— (required)"});
  if (A::kSchema || cs->has_min) {
    c->Number("min", &cs->min, Rule::NonNegative(),
              {"the metric's", "a lower bound", "give `min`, `max` or both; min <= max",
               "— (none)"});
  }
  if (A::kSchema || cs->has_max) {
    c->Number("max", &cs->max, Rule::NonNegative(),
              {"the metric's", "an upper bound", "`settled_fraction`'s bounds <= 1", "— (none)"});
  }
}

template <class A>
void VisitTuner(A* a, TunerSpec* t) {
  a->Object("bounds", [&](auto* b) {
    for (int i = 0; i < kNumGains; ++i) {
      const std::string name = GainNameImpl(i);
      if constexpr (A::kReading) {
        if (!b->Has(name)) continue;
      } else if constexpr (!A::kSchema) {
        if (!t->has_bounds[i]) continue;
      }
      const std::string unit = GainDoc(i).unit;
      const std::string none = t->has_bounds[i] ? "" : "— (not searched)";
      const std::string positive =
          (i == 0 || i == 2 || i == 3 || i == 5) ? "> 0 unless the gain is fixed; " : "";
      b->Object(name, [&](auto* g) {
        GainBounds& gb = t->bounds[i];
        g->Require("min", "missing required field (bounds need both min and max)");
        g->Require("max", "missing required field (bounds need both min and max)");
        g->Number("min", &gb.min, Rule::NonNegative(),
                  {unit, "the lower bound", positive + "<= max; > 0 with `log`", none});
        g->Number("max", &gb.max, Rule::NonNegative(), {unit, "the upper bound", "", none});
        g->Bool("log", &gb.log, {"", "search the gain on a log scale", "", none});
      }, {"", "the search bounds of " + name + "; min = max holds the gain there" +
                  (i == 5 ? "; vref_max is searched only if bounded" : "")});
      if constexpr (A::kReading) t->has_bounds[i] = true;
    }
  }, {"", "the search space: the bounds of each searched gain"});
  a->Object("fixed", [&](auto* f) {
    for (int i = 0; i < kNumGains; ++i) {
      const std::string name = GainNameImpl(i);
      const KeyDoc doc{GainDoc(i).unit, "holds " + name + " at this value (not searched)",
                       "inside `tuner.bounds." + name + "`", "— (searched)"};
      if constexpr (A::kReading || A::kSchema) {
        if (!A::kSchema && !f->Has(name)) continue;
        f->Number(name, &t->fixed[i], GainRule(i), doc);
        if constexpr (A::kReading) t->is_fixed[i] = true;
      } else {
        if (t->is_fixed[i]) f->Number(name, &t->fixed[i], Rule::PositiveOrNone(), doc);
      }
    }
  }, {"", "gains held, not searched, e.g. {\"mu2\": 0} for the gradient family"});
  a->Object("baseline", [&](auto* b) { VisitGains(b, &t->baseline); },
            {"", "the gains every report compares against, and the normalisation's scales"});
  a->StringList("objectives", &t->objectives, StringRule{TunerMetricNames(), ""},
                ListRule{1, 4, true},
                {"", "the aggregated metrics minimised (`settled_fraction` is maximised)"});
  a->ObjectArray("constraints", &t->constraints, ConstraintSpec{},
                 [](auto* c, ConstraintSpec* cs) { VisitConstraint(c, cs); },
                 {"", "bounds on aggregated metrics, e.g. [{\"metric\": \"saturation_duration\", "
                      "\"max\": 2}]; infeasible points never dominate feasible ones"});
  VisitDrivers(a, &t->drivers);
  a->Object("nlopt", [&](auto* n) {
    NloptSpec& s = t->nlopt;
    n->String("algorithm", &s.algorithm, StringRule{DerivativeFreeNloptNames(false), ""},
              {"", "the NLopt algorithm of each run", "a derivative-free NLopt name (LN_*, GN_*, "
                   "AUGLAG, G_MLSL_LDS, ...)"});
    n->String("local_algorithm", &s.local_algorithm, StringRule{DerivativeFreeNloptNames(true), ""},
              {"", "the local optimiser of MLSL and AUGLAG", "an LN_ algorithm"});
    n->Integer("maxeval", &s.maxeval, Rule::Count(0, 1e9),
               {"", "evaluations per run; 0: the run's share of the budget"});
    n->Number("maxtime", &s.maxtime, Rule::NonNegative(), {"s", "time per run; 0: no limit"});
    n->Number("ftol_rel", &s.ftol_rel, Rule::NonNegative(),
              {"", "a run's relative tolerance on the scalarised objective"});
    n->Number("xtol_rel", &s.xtol_rel, Rule::NonNegative(),
              {"", "a run's relative tolerance on the search coordinates"});
    n->Integer("starts", &s.starts, Rule::Count(1, 1000),
               {"", "runs per weight vector: the baseline first, then seeded uniform points"});
    n->Integer("population", &s.population, Rule::Count(0, 100000),
               {"", "the population of CRS2, ISRES, ESCH and MLSL; 0: NLopt's default"});
  }, {"", "the NLopt runs"});
  a->Object("scalarization", [&](auto* s) {
    s->Integer("divisions", &t->scalarization.divisions, Rule::Count(1, 50),
               {"", "h, the simplex lattice of weight vectors (multiples of 1/h)"});
    s->Number("rho", &t->scalarization.rho, Rule::Closed(0.0, 1.0),
              {"", "the augmentation of the weighted Chebyshev function"});
    s->Number("centroid_pull", &t->scalarization.centroid_pull, Rule::Closed(0.0, 1.0),
              {"", "c: each lattice weight w becomes (1 − c) w + c/m"});
  }, {"", "the weight vectors of the NLopt runs"});
  a->Object("ceres", [&](auto* c) {
    CeresSpec& s = t->ceres;
    c->Bool("enabled", &s.enabled, {"", "run Ceres where `tuner.drivers` lists it"});
    c->Integer("max_iterations", &s.max_iterations, Rule::Count(1, 10000),
               {"", "Levenberg-Marquardt iterations"});
    c->Number("decay_time", &s.decay_time, Rule::Positive(),
              {"s", "τ, the desired decay of the ring error"});
    c->Number("sample_every", &s.sample_every, Rule::Positive(),
              {"s", "the spacing of the tracking residuals"});
    c->Number("weight_tracking", &s.weight_tracking, Rule::NonNegative(),
              {"", "w_t, the tracking residuals' weight"});
    c->Number("weight_saturation", &s.weight_saturation, Rule::NonNegative(),
              {"", "w_s, the saturation residual's weight"});
    c->Number("weight_f2", &s.weight_f2, Rule::NonNegative(),
              {"", "w_f, the f2 residual's weight"});
    c->Number("relative_step", &s.relative_step, Rule::OpenClosed(0.0, 0.5),
              {"", "the relative step of the central differences"});
  }, {"", "the Ceres polish of the knee"});
  a->Number("initial_design", &t->initial_design, Rule::Closed(0.0, 0.9),
            {"", "the budget's share of the seeded Latin-hypercube design (0: none)",
             "`tuner.initial_design` + `tuner.refine` <= 0.9"});
  a->Integer("initial_design_per_gain", &t->initial_design_per_gain, Rule::Count(0, 1000),
             {"", "the design's floor: at least this many points per searched gain, up to a "
                  "quarter of the budget (0: no floor)"});
  a->Number("refine", &t->refine, Rule::Closed(0.0, 0.9),
            {"", "the budget's share of the front refinement",
             "`tuner.initial_design` + `tuner.refine` <= 0.9"});
  a->Integer("budget", &t->budget, Rule::Count(1, 1e9),
             {"", "the evaluations, exactly: one evaluation is the whole batch for one distinct "
                  "gains vector"});
  a->Integer("seed", &t->seed, Rule::Count(0, 9007199254740992.0),
             {"", "the seed of every draw of the search"});
  a->Number("progress_every", &t->progress_every, Rule::Positive(),
            {"s", "the interval of the progress lines off a terminal"});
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
  const ListRule families{kMinCompareFamilies, kMaxCompareFamilies, true};
  const KeyDoc families_doc{"",
                            "the families `ringtune compare` puts side by side, in table order"};
  if constexpr (A::kReading || A::kSchema) {
    a->EnumList("families", &c->families, kCompareFamilies, families, families_doc);
  } else {
    if (c->families != CompareSpec{}.families) {
      a->EnumList("families", &c->families, kCompareFamilies, families, families_doc);
    }
  }
  a->Object("gradient", [&](auto* g) { VisitGains(g, &c->gradient); },
            {"", "the gradient family's configured gains"});
  a->Object("damped", [&](auto* g) { VisitGains(g, &c->damped); },
            {"", "the damped family's configured gains"});
  a->Object("gradient_vref_max", [&](auto* b) {
    b->Number("min", &c->gradient_vref_max.min, Rule::Positive(),
              {"m/s", "the lower bound", "<= max"});
    b->Number("max", &c->gradient_vref_max.max, Rule::Positive(), {"m/s", "the upper bound"});
    b->Bool("log", &c->gradient_vref_max.log, {"", "search the cap on a log scale"});
  }, {"", "the search bounds of the gradient family's vref_max (its mu2 is held at 0)"});
}

template <class A>
void VisitSanity(A* a, SanitySpec* s) {
  a->ObjectArray("thresholds", &s->thresholds, ConstraintSpec{},
                 [](auto* c, ConstraintSpec* cs) {
                   VisitBound(c, cs);
                   if constexpr (std::remove_pointer_t<decltype(c)>::kReading) {
                     CheckMetricName(c->PathOf("metric"), cs->metric);
                   }
                 },
                 {"", "upper bounds that one feasible front point must meet together, "
                      "[{\"metric\": M, \"max\": X}]"});
  a->Bool("no_worse_than_baseline", &s->no_worse_than_baseline,
          {"", "the passing point must also be no worse than the baseline on every objective"});
  a->Number("max_wall_time_s", &s->max_wall_time_s, Rule::Positive(),
            {"s", "the run's wall-time limit"});
  // The two keys below are written to the resolved config only when they are not the
  // default, so that the report of a config without them does not carry them either.
  const SanitySpec defaults;
  constexpr bool every = A::kReading || A::kSchema;
  if (every || s->on_max_wall_time != defaults.on_max_wall_time) {
    a->Enum("on_max_wall_time", &s->on_max_wall_time,
            {{"fail", SanitySpec::OnWallTime::kFail}, {"warn", SanitySpec::OnWallTime::kWarn}},
            {"", "`fail`: a run over the limit fails; `warn`: it only warns"});
  }
  if (every || s->min_improvement != defaults.min_improvement) {
    a->Number("min_improvement", &s->min_improvement, Rule::NonNegative(),
              {"", "> 0: the passing point must also beat the baseline by this much on one "
                   "objective (objective over the baseline's value); 0: off"});
  }
}

}  // namespace ringtune
