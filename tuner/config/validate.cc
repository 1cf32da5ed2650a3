// The rules that span several fields: one validation boundary per spec struct, in the way of
// Ceres's Solver::Options::IsValid(std::string*). Load() runs them on every config after its
// sections were read; Resolve() runs them again after a typed edit.
#include <algorithm>
#include <cmath>
#include <string>

#include "ringtune/config/config.h"
#include "tuner/config/config_io.h"
#include "tuner/config/sections.h"

namespace ringtune {

namespace {

/// Runs a throwing check as an IsValid(): false and the message on a ConfigError.
template <class F>
bool Holds(F check, std::string* error) {
  try {
    check();
    return true;
  } catch (const ConfigError& e) {
    if (error != nullptr) *error = e.what();
    return false;
  }
}

/// Rules that involve more than one field.
void CheckSim(const SimSettings& s) {
  if (s.dt > s.T) {
    throw ConfigError("sim.dt: " + ShowNumber(s.dt) + " must be <= sim.T (" + ShowNumber(s.T) +
                      ")");
  }
  const double steps = s.T / s.dt;
  if (std::fabs(steps - std::round(steps)) > 1e-9 * std::max(1.0, steps)) {
    throw ConfigError("sim.T: " + ShowNumber(s.T) + " must be a whole multiple of sim.dt (" +
                      ShowNumber(s.dt) + ")");
  }
  if (steps > 1e8) {
    throw ConfigError("sim.T: " + ShowNumber(s.T) + " gives " + ShowNumber(std::round(steps)) +
                      " steps of sim.dt, more than the limit of 1e8");
  }
}

void CheckScenarios(const ScenariosSpec& sc) {
  long total = (sc.include_base ? 1 : 0) + static_cast<long>(sc.explicit_list.size());
  for (const GeneratorSpec& g : sc.generators) total += g.count;
  if (total > kMaxScenarios) {
    throw ConfigError("scenarios: " + std::to_string(total) + " scenarios in total, more than " +
                      "the limit of " + std::to_string(kMaxScenarios));
  }
  if (!sc.include_base && sc.explicit_list.empty() && sc.generators.empty()) {
    throw ConfigError(
        "scenarios: the batch is empty (include_base is false and there are no explicit "
        "scenarios or generators)");
  }
}

/// Cross-field rules of the tuner section.
void CheckTuner(const TunerSpec& t) {
  for (int i = 0; i < kNumGains; ++i) {
    if (!t.has_bounds[i]) continue;
    const std::string path = std::string("tuner.bounds.") + GainNameImpl(i);
    const GainBounds& gb = t.bounds[i];
    if (!(gb.min >= 0.0) || !(gb.max >= 0.0)) {
      throw ConfigError(path + ": [" + ShowNumber(gb.min) + ", " + ShowNumber(gb.max) +
                        "] must be >= 0");
    }
    if (gb.min > gb.max) {
      throw ConfigError(path + ": min " + ShowNumber(gb.min) + " > max " + ShowNumber(gb.max));
    }
    if (gb.log && gb.min <= 0.0) {
      throw ConfigError(path + ".min: " + ShowNumber(gb.min) + " must be > 0 for a log-scale gain");
    }
  }
  if (t.budget < 1) throw ConfigError("tuner.budget: " + std::to_string(t.budget) + " must be >= 1");
  if (t.seed < 0) throw ConfigError("tuner.seed: " + std::to_string(t.seed) + " must be >= 0");
  for (size_t i = 0; i < t.objectives.size(); ++i) {
    const std::string path = "tuner.objectives[" + std::to_string(i) + "]";
    CheckTunerMetricName(path, t.objectives[i]);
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
    const ConstraintSpec& c = t.constraints[i];
    CheckTunerMetricName(path + ".metric", c.metric);
    if (c.has_min && c.has_max && c.min > c.max) {
      throw ConfigError(path + ": min " + ShowNumber(c.min) + " > max " + ShowNumber(c.max));
    }
    if (c.metric == kSettledFractionName && ((c.has_min && c.min > 1) || (c.has_max && c.max > 1))) {
      throw ConfigError(path + ": settled_fraction is a share in [0, 1]; " +
                        (c.has_min && c.min > 1 ? "min " + ShowNumber(c.min)
                                                : "max " + ShowNumber(c.max)) +
                        " > 1");
    }
    for (size_t j = 0; j < i; ++j) {
      if (t.constraints[j].metric == t.constraints[i].metric) {
        throw ConfigError(path + ".metric: \"" + t.constraints[i].metric +
                          "\" is already bounded by tuner.constraints[" + std::to_string(j) +
                          "] (" + (t.constraints[j].has_max
                                       ? "max " + ShowNumber(t.constraints[j].max)
                                       : "min " + ShowNumber(t.constraints[j].min)) +
                          "); give one bound per metric");
      }
    }
    // overshoot is the max of its two components: bounding it below a component's bound is
    // redundant, above it contradicts nothing; but bounding it below zero is impossible and
    // is rejected by the rule above. A component bounded above overshoot's bound is
    // contradictory only in the sense of being ineffective, so it is allowed.
  }
  if (t.initial_design + t.refine > 0.9) {
    throw ConfigError("tuner.refine: " + ShowNumber(t.refine) + " + tuner.initial_design " +
                      ShowNumber(t.initial_design) + " > 0.9 (leave the optimisers a tenth)");
  }
  if (t.drivers.empty()) throw ConfigError("tuner.drivers: [] must be a non-empty array of names");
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
    const std::vector<std::string>& names = NloptAlgorithmNames();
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


void CheckCompare(const CompareSpec& c) {
  auto list = [&c]() {
    std::string t = "[";
    for (size_t i = 0; i < c.families.size(); ++i)
      t += std::string(i ? ", " : "") + "\"" + CompareFamilyName(c.families[i]) + "\"";
    return t + "]";
  };
  if (c.families.size() < kMinCompareFamilies || c.families.size() > kMaxCompareFamilies) {
    throw ConfigError("compare.families: " + list() + " must name " +
                      std::to_string(kMinCompareFamilies) + " to " +
                      std::to_string(kMaxCompareFamilies) + " families (" +
                      std::to_string(c.families.size()) + " given)");
  }
  for (size_t i = 0; i < c.families.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (c.families[j] == c.families[i]) {
        throw ConfigError("compare.families[" + std::to_string(i) + "]: \"" +
                          CompareFamilyName(c.families[i]) + "\" is listed twice (also at [" +
                          std::to_string(j) + "]); each family may appear once");
      }
    }
  }
  if (c.gradient_vref_max.min > c.gradient_vref_max.max) {
    throw ConfigError("compare.gradient_vref_max: min " + ShowNumber(c.gradient_vref_max.min) +
                      " > max " + ShowNumber(c.gradient_vref_max.max));
  }
}

void CheckSanity(const SanitySpec& s, const TunerSpec& t) {
  for (size_t i = 0; i < s.thresholds.size(); ++i) {
    const std::string& m = s.thresholds[i].metric;
    if (std::find(t.objectives.begin(), t.objectives.end(), m) == t.objectives.end()) {
      std::string list;
      for (const std::string& o : t.objectives) list += (list.empty() ? "" : ", ") + o;
      throw ConfigError("sanity.thresholds[" + std::to_string(i) + "].metric: \"" + m +
                        "\" is not one of tuner.objectives (" + list + ")");
    }
  }
}

}  // namespace

bool IsValid(const SimSettings& s, std::string* error) { return Holds([&] { CheckSim(s); }, error); }
bool IsValid(const ScenariosSpec& s, std::string* error) {
  return Holds([&] { CheckScenarios(s); }, error);
}
bool IsValid(const TunerSpec& t, std::string* error) { return Holds([&] { CheckTuner(t); }, error); }
bool IsValid(const CompareSpec& c, std::string* error) {
  return Holds([&] { CheckCompare(c); }, error);
}
bool IsValid(const SanitySpec& s, const TunerSpec& t, std::string* error) {
  return Holds([&] { CheckSanity(s, t); }, error);
}

bool IsValid(const Config& c, std::string* error) {
  return IsValid(c.sim, error) && IsValid(c.scenarios, error) && IsValid(c.tuner, error) &&
         IsValid(c.compare, error) && IsValid(c.sanity, c.tuner, error);
}

void Validate(const Config& c) {
  std::string error;
  if (!IsValid(c, &error)) throw ConfigError(error);
}

}  // namespace ringtune
