#include "tuner/config.h"

#include <nlopt.h>

#include <algorithm>
#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <type_traits>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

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
      a->Fail("gamma0", "does not apply to leader kind sturn (it flies level, gamma = 0)");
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

const std::vector<std::pair<const char*, LeaderKind>> kLeaderKinds = {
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

const char* GainNameImpl(int i) {
  static const char* const kNames[kNumGains] = {"mu1", "mu2", "k", "k2", "k3", "vref_max"};
  return kNames[i];
}

/// The rule of gain i, as in VisitGains (a fixed gain obeys it too).
Rule GainRule(int i) {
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

/// Rejects a metric name that is not in the registry, with a suggestion.
void CheckMetricName(const std::string& path, const std::string& name) {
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
        if constexpr (A::kReading) {
          if (gb.min > gb.max) {
            throw ConfigError(g->path() + ": min " + ShowNumber(gb.min) + " > max " +
                              ShowNumber(gb.max));
          }
          if (gb.log && gb.min <= 0.0) {
            throw ConfigError(g->path() + ".min: " + ShowNumber(gb.min) +
                              " must be > 0 for a log-scale gain");
          }
        }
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
                 [](auto* c, ConstraintSpec* cs) { VisitBound(c, cs); });
  VisitStringList(a, "drivers", &t->drivers);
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
  a->Integer("budget", &t->budget, Rule::Count(1, 1e9));
  a->Integer("seed", &t->seed, Rule::Count(0, 9007199254740992.0));
  a->Number("progress_every", &t->progress_every, Rule::Positive());
}

/// Cross-field rules of the tuner section.
void CheckTuner(const TunerSpec& t) {
  for (size_t i = 0; i < t.objectives.size(); ++i) {
    const std::string path = "tuner.objectives[" + std::to_string(i) + "]";
    CheckMetricName(path, t.objectives[i]);
    for (size_t j = 0; j < i; ++j) {
      if (t.objectives[j] == t.objectives[i]) {
        throw ConfigError(path + ": \"" + t.objectives[i] + "\" is already tuner.objectives[" +
                          std::to_string(j) + "]");
      }
    }
  }
  if (t.objectives.size() > 4) {
    throw ConfigError("tuner.objectives: " + std::to_string(t.objectives.size()) +
                      " objectives, at most 4 (the exact hypervolume's limit)");
  }
  for (size_t i = 0; i < t.constraints.size(); ++i) {
    const std::string path = "tuner.constraints[" + std::to_string(i) + "]";
    CheckMetricName(path + ".metric", t.constraints[i].metric);
    for (size_t j = 0; j < i; ++j) {
      if (t.constraints[j].metric == t.constraints[i].metric) {
        throw ConfigError(path + ".metric: \"" + t.constraints[i].metric +
                          "\" is already bounded by tuner.constraints[" + std::to_string(j) +
                          "] (max " + ShowNumber(t.constraints[j].max) +
                          "); give one bound per metric");
      }
    }
    // overshoot is the max of its two components: bounding it below a component's bound is
    // redundant, above it contradicts nothing; but bounding it below zero is impossible and
    // is rejected by the rule above. A component bounded above overshoot's bound is
    // contradictory only in the sense of being ineffective, so it is allowed.
  }
  for (size_t i = 0; i < t.drivers.size(); ++i) {
    const std::string& d = t.drivers[i];
    if (d != "nlopt" && d != "ceres") {
      const std::string hint = DidYouMean(d, {"nlopt", "ceres"});
      throw ConfigError("tuner.drivers[" + std::to_string(i) + "]: \"" + d +
                        "\" must be one of nlopt, ceres" +
                        (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
    }
  }
  int free = 0;
  for (int i = 0; i < kNumGains; ++i) {
    const std::string name = GainNameImpl(i);
    if (t.is_fixed[i] && t.has_bounds[i] &&
        (t.fixed[i] < t.bounds[i].min || t.fixed[i] > t.bounds[i].max)) {
      const std::string value = std::isinf(t.fixed[i]) ? "null (no cap)" : ShowNumber(t.fixed[i]);
      throw ConfigError("tuner.fixed." + name + ": " + value +
                        " is outside tuner.bounds." + name + " [" + ShowNumber(t.bounds[i].min) +
                        ", " + ShowNumber(t.bounds[i].max) + "]");
    }
    if (t.is_fixed[i]) continue;
    if (!t.has_bounds[i]) continue;
    if (i == 0 && t.bounds[i].min <= 0.0) {
      throw ConfigError("tuner.bounds.mu1.min: " + ShowNumber(t.bounds[i].min) +
                        " must be > 0 (mu1 = 0 makes M singular)");
    }
    if ((i == 2 || i == 3 || i == 5) && t.bounds[i].min <= 0.0) {
      throw ConfigError("tuner.bounds." + name + ".min: " + ShowNumber(t.bounds[i].min) +
                        " must be > 0");
    }
    if (t.bounds[i].min < t.bounds[i].max) ++free;
  }
  if (free == 0) throw ConfigError("tuner: every gain is fixed; nothing to tune");
  auto check_alg = [](const std::string& path, const std::string& name) {
    // Looked up by name: nlopt_algorithm_from_string returns -1 for an unknown name, which is
    // not a value of the enum (undefined behaviour to hold in an nlopt_algorithm).
    std::vector<std::string> names;
    for (int k = 0; k < NLOPT_NUM_ALGORITHMS; ++k)
      names.push_back(nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(k)));
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      const std::string hint = DidYouMean(name, names);
      throw ConfigError(path + ": \"" + name + "\" is not an NLopt algorithm" +
                        (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
    }
    const std::string n = name;
    if (n.rfind("LD_", 0) == 0 || n.rfind("GD_", 0) == 0) {
      throw ConfigError(path + ": \"" + name +
                        "\" needs gradients, which ringtune does not provide (use an LN_ or GN_ "
                        "algorithm)");
    }
  };
  check_alg("tuner.nlopt.algorithm", t.nlopt.algorithm);
  check_alg("tuner.nlopt.local_algorithm", t.nlopt.local_algorithm);
  if (t.nlopt.local_algorithm.rfind("LN_", 0) != 0) {
    throw ConfigError("tuner.nlopt.local_algorithm: \"" + t.nlopt.local_algorithm +
                      "\" must be a local derivative-free (LN_) algorithm");
  }
}

template <class A>
void VisitCompare(A* a, CompareSpec* c) {
  a->Object("gradient", [&](auto* g) { VisitGains(g, &c->gradient); });
  a->Object("damped", [&](auto* g) { VisitGains(g, &c->damped); });
  a->Object("gradient_vref_max", [&](auto* b) {
    b->Number("min", &c->gradient_vref_max.min, Rule::Positive());
    b->Number("max", &c->gradient_vref_max.max, Rule::Positive());
    b->Bool("log", &c->gradient_vref_max.log);
    if constexpr (std::remove_pointer_t<decltype(b)>::kReading) {
      if (c->gradient_vref_max.min > c->gradient_vref_max.max) {
        throw ConfigError(b->path() + ": min " + ShowNumber(c->gradient_vref_max.min) +
                          " > max " + ShowNumber(c->gradient_vref_max.max));
      }
    }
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
}

template <class A>
void VisitConfig(A* a, Config* c) {
  a->String("name", &c->name);
  a->String("description", &c->description);
  a->Object("leader", [&](auto* s) { VisitLeader(s, &c->leader); });
  a->Object("follower", [&](auto* s) { VisitFollower(s, &c->follower); });
  a->Object("ring", [&](auto* s) { VisitRing(s, &c->ring); });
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

// ---------------------------------------------------------------------------------------------

namespace {

/// Rules that involve more than one field.
void CheckCrossField(const Config& c) {
  const SimSettings& s = c.sim;
  if (s.dt > s.T) {
    throw ConfigError("sim.dt: " + ShowNumber(s.dt) + " must be <= sim.T (" + ShowNumber(s.T) +
                      ")");
  }
  const double steps = s.T / s.dt;
  if (std::fabs(steps - std::round(steps)) > 1e-9 * std::max(1.0, steps)) {
    throw ConfigError("sim.T: " + ShowNumber(s.T) + " must be a whole multiple of sim.dt (" +
                      ShowNumber(s.dt) + ")");
  }
  const ScenariosSpec& sc = c.scenarios;
  if (!sc.include_base && sc.explicit_list.empty() && sc.generators.empty()) {
    throw ConfigError(
        "scenarios: the batch is empty (include_base is false and there are no explicit "
        "scenarios or generators)");
  }
  if (steps > 1e8) {
    throw ConfigError("sim.T: " + ShowNumber(s.T) + " gives " + ShowNumber(std::round(steps)) +
                      " steps of sim.dt, more than the limit of 1e8");
  }
}

/// Replaces every byte that is not part of a well-formed UTF-8 sequence with U+FFFD, so that a
/// message (which may quote a file name, an argument or a parse error's raw bytes) can always
/// be embedded in JSON output.
std::string ValidUtf8(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (c < 0x80) {
      len = 1;
    } else if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;  // no overlong forms
      if (c == 0xED) hi = 0x9F;  // no surrogates
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;  // <= U+10FFFF
    }
    bool ok = len > 0 && i + len <= s.size();
    for (size_t j = 1; ok && j < len; ++j) {
      const unsigned char b = static_cast<unsigned char>(s[i + j]);
      ok = j == 1 ? (b >= lo && b <= hi) : (b >= 0x80 && b <= 0xBF);
    }
    if (ok) {
      out.append(s, i, len);
      i += len;
    } else {
      out += "\xEF\xBF\xBD";
      ++i;
    }
  }
  return out;
}

/// Configs are small; this bound stops `ringtune simulate /dev/zero` from eating the memory.
constexpr std::streamsize kMaxConfigBytes = 64 << 20;

std::string ReadFile(const std::string& path) {
  struct stat st;
  if (stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    throw ConfigError("cannot read config '" + path + "': " + std::strerror(EISDIR));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError("cannot read config '" + path + "': " + std::strerror(errno));
  }
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<size_t>(in.gcount()));
    if (static_cast<std::streamsize>(text.size()) > kMaxConfigBytes) {
      throw ConfigError("cannot read config '" + path + "': larger than 64 MiB");
    }
  }
  if (in.bad()) throw ConfigError("cannot read config '" + path + "': read error");
  return text;
}

/// The deepest nesting a config may use (it needs 4: scenarios.generators[i].wind.constant).
/// Deeper documents are refused at parse time: printing or copying them recurses.
constexpr size_t kMaxJsonDepth = 64;

/// Follows nlohmann's parser callbacks to know the JSON path of the value being parsed, and
/// rejects what nlohmann would accept silently: a key repeated in one object (nlohmann keeps
/// the last) and nesting deeper than kMaxJsonDepth.
class JsonScanner {
 public:
  JsonScanner(std::string origin, std::string base)
      : origin_(std::move(origin)), base_(std::move(base)) {}

  /// The JSON path of the value being parsed (with_key: including the current object key).
  std::string Path(bool with_key = true) const {
    std::string p = base_;
    for (size_t i = 0; i < stack_.size(); ++i) {
      const Frame& f = stack_[i];
      if (!f.object) {
        p += "[" + std::to_string(f.index) + "]";
      } else if (f.has_key && (with_key || i + 1 < stack_.size())) {
        p += (p.empty() ? "" : ".") + f.key;
      }
    }
    return p;
  }

  bool operator()(int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        if (stack_.size() >= kMaxJsonDepth) {
          std::string where = Path();
          if (where.size() > 60) where = where.substr(0, 57) + "...";
          throw ConfigError(origin_ + ": " + (where.empty() ? "" : where + ": ") +
                            "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        }
        stack_.emplace_back();
        stack_.back().object = event == Event::object_start;
        break;
      case Event::key: {
        Frame& f = stack_.back();
        f.key = parsed.get<std::string>();
        f.has_key = true;
        if (!f.keys.insert(f.key).second) {
          const std::string object = Path(false);
          throw ConfigError(origin_ + ": duplicate key " + Show(parsed) + " in " +
                            (object.empty() ? "the top-level object" : object) +
                            " (a key may appear only once in an object)");
        }
        break;
      }
      case Event::object_end:
      case Event::array_end:
        stack_.pop_back();
        ElementDone();
        break;
      case Event::value:
        ElementDone();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object = false;
    bool has_key = false;
    std::string key;
    size_t index = 0;  // arrays: the index of the element being parsed
    std::set<std::string> keys;
  };
  void ElementDone() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
  }

  std::string origin_, base_;
  std::vector<Frame> stack_;
};

/// Parses JSON text with JsonScanner's checks. `origin` prefixes the messages, `base` is the
/// JSON path of the text's root ("" for a whole config). A syntax error is left to the caller
/// (nlohmann::json::parse_error); a number too large for a double is a ConfigError naming its
/// path.
nlohmann::json ParseJson(const std::string& text, const std::string& origin,
                         const std::string& base) {
  JsonScanner scanner(origin, base);
  try {
    return nlohmann::json::parse(
        text, [&scanner](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
          return scanner(depth, event, parsed);
        });
  } catch (const nlohmann::json::out_of_range& e) {
    // "[json.exception.out_of_range.406] number overflow parsing '1e400'"
    const std::string what = e.what();
    const size_t open = what.find('\''), close = what.rfind('\'');
    const std::string token =
        open != std::string::npos && close > open ? what.substr(open + 1, close - open - 1) : what;
    const std::string path = scanner.Path();
    throw ConfigError((path.empty() ? origin : path) + ": " + token +
                      " must be a finite number (too large for a double)");
  }
}

std::string StemOf(const std::string& source) {
  std::string s = source;
  if (s.rfind("builtin:", 0) == 0) return s.substr(8);
  const size_t slash = s.find_last_of('/');
  if (slash != std::string::npos) s = s.substr(slash + 1);
  const size_t dot = s.rfind('.');
  if (dot != std::string::npos && dot > 0) s = s.substr(0, dot);
  return s;
}

std::string CleanJsonError(const std::string& what) {
  // "[json.exception.parse_error.101] parse error at line 1, ..." -> "parse error at line 1, ..."
  const size_t close = what.find("] ");
  return close == std::string::npos ? what : what.substr(close + 2);
}

/// A hint when a parse error is at a bare NaN or Infinity (as Python's json.dump writes them).
/// `byte` is the parse error's position: the 1-based index of the last character read.
std::string NonFiniteLiteralHint(const std::string& text, size_t byte) {
  if (byte == 0 || byte > text.size()) return "";
  auto word_char = [](char c) {
    return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '+' || c == '-';
  };
  size_t begin = byte - 1, end = byte - 1;
  while (begin > 0 && word_char(text[begin - 1])) --begin;
  while (end < text.size() && word_char(text[end])) ++end;
  std::string word = text.substr(begin, end - begin);
  for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!word.empty() && (word[0] == '-' || word[0] == '+')) word = word.substr(1);
  if (word != "nan" && word != "inf" && word != "infinity") return "";
  return " (NaN and Infinity are not JSON numbers; every number must be finite)";
}

}  // namespace

FollowerInit ResolveFollower(const FollowerSpec& spec, const LeaderModel& leader) {
  const LeaderState l0 = leader.Eval(0.0);
  FollowerInit init;
  init.position = spec.has_offset ? Vec3(l0.p + l0.R * spec.offset) : spec.position;
  init.velocity =
      spec.speed * LeaderRotation(l0.gamma + spec.climb_error, l0.chi + spec.heading_error).col(0);
  return init;
}

Config ConfigFromJson(const nlohmann::json& doc, const std::string& default_name) {
  if (!doc.is_object()) throw ConfigError("config: " + Show(doc) + " must be a JSON object");
  Config c;
  JsonReader reader(&doc, "");
  VisitConfig(&reader, &c);
  reader.Finish();
  CheckCrossField(c);
  CheckTuner(c.tuner);
  for (size_t i = 0; i < c.sanity.thresholds.size(); ++i) {
    const std::string& m = c.sanity.thresholds[i].metric;
    if (std::find(c.tuner.objectives.begin(), c.tuner.objectives.end(), m) ==
        c.tuner.objectives.end()) {
      std::string list;
      for (const std::string& o : c.tuner.objectives) list += (list.empty() ? "" : ", ") + o;
      throw ConfigError("sanity.thresholds[" + std::to_string(i) + "].metric: \"" + m +
                        "\" is not one of tuner.objectives (" + list + ")");
    }
  }
  if (c.name.empty()) c.name = default_name;
  for (size_t i = 0; i < c.scenarios.explicit_list.size(); ++i) {
    if (c.scenarios.explicit_list[i].name.empty())
      c.scenarios.explicit_list[i].name = "explicit-" + std::to_string(i);
  }

  JsonWriter writer(&c.resolved);
  c.resolved = nlohmann::json::object();
  VisitConfig(&writer, &c);
  return c;
}

void ApplyOverride(const std::string& assignment, nlohmann::json* doc) {
  static const nlohmann::json kDefaults = ConfigFromJson(nlohmann::json::object(), "").resolved;
  const nlohmann::json* defaults = &kDefaults;
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + assignment + ": expected path=value");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (ValidUtf8(assignment) != assignment) {
    throw ConfigError("--set " + ValidUtf8(path) + ": not valid UTF-8");
  }
  nlohmann::json value;
  try {
    // Messages about the value name it by the path as written after --set.
    value = ParseJson(text, "--set " + path, path);
  } catch (const nlohmann::json::exception&) {
    value = text;  // a bare word such as sturn
  }
  nlohmann::json* node = doc;
  std::string walked;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    const std::string seg = path.substr(start, dot == std::string::npos ? std::string::npos
                                                                        : dot - start);
    if (seg.empty()) throw ConfigError("--set " + assignment + ": empty path segment");
    const bool last = dot == std::string::npos;
    const std::string here = walked.empty() ? seg : walked + "." + seg;
    if (node->is_array()) {
      const bool numeric = seg.find_first_not_of("0123456789") == std::string::npos;
      if (!numeric || seg.size() > 9 || std::stoul(seg) >= node->size()) {
        throw ConfigError("--set " + path + ": " + walked + " is an array of " +
                          std::to_string(node->size()) + ", index '" + seg + "' is not in it");
      }
      node = &(*node)[std::stoul(seg)];
      defaults = nullptr;
    } else {
      if (node->is_null()) *node = nlohmann::json::object();
      if (!node->is_object()) {
        throw ConfigError("--set " + path + ": " + walked + " is " + Show(*node) +
                          ", not an object");
      }
      // An array the file leaves at its default starts from the default, so that
      // `--set controller.ubar.1=7` edits the default [10, 5, 5].
      const bool known = defaults != nullptr && defaults->is_object() && defaults->contains(seg);
      if (!last && !node->contains(seg) && known && (*defaults)[seg].is_array()) {
        (*node)[seg] = (*defaults)[seg];
      }
      defaults = known ? &(*defaults)[seg] : nullptr;
      node = &(*node)[seg];
    }
    if (last) {
      *node = value;
      return;
    }
    walked = here;
    start = dot + 1;
  }
}

Config ParseConfig(const std::string& text, const std::string& origin,
                   const std::vector<std::string>& overrides) {
  try {
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
      throw ConfigError(origin + ": empty config (a config is a JSON object; {} gives the "
                                 "paper's defaults)");
    }
    nlohmann::json doc;
    try {
      doc = ParseJson(text, origin, "");
    } catch (const nlohmann::json::parse_error& e) {
      throw ConfigError(origin + ": not valid JSON: " + CleanJsonError(e.what()) +
                        NonFiniteLiteralHint(text, e.byte));
    } catch (const nlohmann::json::exception& e) {
      throw ConfigError(origin + ": not valid JSON: " + CleanJsonError(e.what()));
    }
    // Before any override, so that a root that is not an object is reported as such.
    if (!doc.is_object()) throw ConfigError("config: " + Show(doc) + " must be a JSON object");
    for (const std::string& o : overrides) ApplyOverride(o, &doc);
    return ConfigFromJson(doc, ValidUtf8(StemOf(origin)));
  } catch (const ConfigError& e) {
    // Messages may quote raw bytes (a file name, a parse error's "last read"); keep them
    // valid UTF-8 so that they can be embedded in JSON.
    const std::string what = e.what();
    const std::string clean = ValidUtf8(what);
    if (clean == what) throw;
    throw ConfigError(clean);
  }
}

Config LoadConfig(const std::string& source, const std::vector<std::string>& overrides) {
  if (source.rfind("builtin:", 0) == 0) {
    const std::string name = source.substr(8);
    const std::string text = BuiltinConfigText(name);
    if (text.empty()) {
      std::string list;
      for (const std::string& n : BuiltinConfigNames()) list += (list.empty() ? "" : ", ") + n;
      throw ConfigError("unknown builtin config '" + ValidUtf8(name) + "' (builtin configs: " +
                        list + ")");
    }
    return ParseConfig(text, source, overrides);
  }
  std::string text;
  try {
    text = ReadFile(source);
  } catch (const ConfigError& e) {
    throw ConfigError(ValidUtf8(e.what()));
  }
  return ParseConfig(text, source, overrides);
}

const char* GainName(int i) { return GainNameImpl(i); }

double GainAt(const Gains& g, int i) {
  switch (i) {
    case 0: return g.mu1;
    case 1: return g.mu2;
    case 2: return g.k;
    case 3: return g.k2;
    case 4: return g.k3;
    default: return g.vref_max;
  }
}

void SetGain(Gains* g, int i, double value) {
  switch (i) {
    case 0: g->mu1 = value; break;
    case 1: g->mu2 = value; break;
    case 2: g->k = value; break;
    case 3: g->k2 = value; break;
    case 4: g->k3 = value; break;
    default: g->vref_max = value; break;
  }
}

Gains GainsFromJson(const nlohmann::json& object, const Gains& base, const std::string& path) {
  if (!object.is_object()) throw ConfigError(path + ": " + Show(object) + " must be an object");
  Gains g = base;
  JsonReader reader(&object, path);
  VisitGains(&reader, &g);
  reader.Finish();
  return g;
}

nlohmann::json GainsJson(const Gains& gains) {
  nlohmann::json j = nlohmann::json::object();
  Gains g = gains;
  JsonWriter writer(&j);
  VisitGains(&writer, &g);
  return j;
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

namespace ringtune {

const std::vector<std::pair<std::string, std::string>>& EmbeddedConfigs();  // generated

std::vector<std::string> BuiltinConfigNames() {
  std::vector<std::string> names;
  for (const auto& c : EmbeddedConfigs()) names.push_back(c.first);
  return names;
}

std::string BuiltinConfigText(const std::string& name) {
  for (const auto& c : EmbeddedConfigs()) {
    if (c.first == name) return c.second;
  }
  return "";
}

}  // namespace ringtune
