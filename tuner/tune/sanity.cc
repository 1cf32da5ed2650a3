#include "ringtune/tune/sanity.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "ringtune/config/json.h"

namespace ringtune {

namespace {

constexpr double kNoMargin = std::numeric_limits<double>::quiet_NaN();

/// What one front point achieves against the point checks.
struct PointResult {
  std::vector<SanityCheck> checks;
  std::vector<std::string> misses;  ///< one text per failed check
};

PointResult CheckPoint(const TuneSummary& s, const SanitySpec& spec, const FrontPoint& p) {
  PointResult r;
  const std::vector<std::string>& names = s.config.tuner.objectives;
  const std::vector<double>& f = p.record.objectives;
  const std::vector<double>& base = s.baseline.objectives;
  for (const ConstraintSpec& t : spec.thresholds) {
    const size_t k = static_cast<size_t>(
        std::find(names.begin(), names.end(), t.metric) - names.begin());
    const double v = f.at(k);
    SanityCheck c;
    c.name = "threshold:" + t.metric;
    c.margin = t.max - v;
    const char* unit = MetricUnit(t.metric);
    c.unit = unit != nullptr ? unit : "";
    c.passed = !(v > t.max);
    c.detail = fmt::format("{} = {} (max {})", t.metric, HumanNumber(v), HumanNumber(t.max));
    if (!c.passed) {
      r.misses.push_back(fmt::format("{} = {:.6g} > {:.6g} (over by {:.6g})", t.metric, v, t.max,
                                     v - t.max));
      c.detail = r.misses.back();
    }
    r.checks.push_back(c);
  }
  // Normalised gains on the baseline: positive where the point is better.
  std::vector<double> gain(f.size());
  for (size_t i = 0; i < f.size(); ++i) gain[i] = (base[i] - f[i]) / s.scales.at(i);
  if (spec.no_worse_than_baseline) {
    SanityCheck c;
    c.name = "no_worse_than_baseline";
    c.unit = "normalised";
    c.margin = gain.empty() ? 0.0 : *std::min_element(gain.begin(), gain.end());
    c.passed = true;
    c.detail = "no objective is worse than the baseline's";
    for (size_t i = 0; i < f.size(); ++i) {
      if (f[i] > base[i]) {
        r.misses.push_back(fmt::format("{} = {:.6g} is worse than the baseline's {:.6g} (by {:.6g})",
                                       names[i], f[i], base[i], f[i] - base[i]));
        c.detail = (c.passed ? "" : c.detail + "; ") + r.misses.back();
        c.passed = false;
      }
    }
    r.checks.push_back(c);
  }
  if (spec.min_improvement > 0) {
    size_t best = 0;
    for (size_t i = 1; i < gain.size(); ++i) {
      if (gain[i] > gain[best]) best = i;
    }
    SanityCheck c;
    c.name = "improves_on_baseline";
    c.unit = "normalised";
    const double g = gain.empty() ? 0.0 : gain[best];
    c.margin = g - spec.min_improvement;
    c.passed = g >= spec.min_improvement;
    c.detail = fmt::format("best improvement {} on {} (min_improvement {})", HumanNumber(g),
                           gain.empty() ? std::string("-") : names[best],
                           HumanNumber(spec.min_improvement));
    if (!c.passed) {
      r.misses.push_back(fmt::format(
          "an improvement on the baseline of {:.6g} (on {}) < sanity.min_improvement {:.6g} "
          "(short by {:.6g})",
          g, gain.empty() ? std::string("-") : names[best], spec.min_improvement,
          spec.min_improvement - g));
      c.detail = r.misses.back();
    }
    r.checks.push_back(c);
  }
  return r;
}

/// The point checks `spec` configures, each marked skipped with `why`: what the JUnit file and
/// the report list when an earlier failure stops the checks.
void AddSkippedPointChecks(const SanitySpec& spec, bool with_feasible_point,
                           const std::string& why, std::vector<SanityCheck>* checks) {
  auto skip = [&](const std::string& name, const std::string& unit) {
    SanityCheck c;
    c.name = name;
    c.passed = false;
    c.skipped = true;
    c.margin = kNoMargin;
    c.unit = unit;
    c.detail = "not run: " + why;
    checks->push_back(c);
  };
  if (with_feasible_point) skip("feasible_point", "");
  for (const ConstraintSpec& t : spec.thresholds) {
    const char* unit = MetricUnit(t.metric);
    skip("threshold:" + t.metric, unit != nullptr ? unit : "");
  }
  if (spec.no_worse_than_baseline) skip("no_worse_than_baseline", "normalised");
  if (spec.min_improvement > 0) skip("improves_on_baseline", "normalised");
}

}  // namespace

SanitySummary CheckSanityDetailed(const TuneSummary& s, const SanitySpec& spec) {
  SanitySummary out;
  std::vector<std::string>& failures = out.failures;
  const std::vector<FrontPoint>& front = s.front;

  SanityCheck finite{"finite", true, false, kNoMargin, "", "every front objective and gain is finite"};
  for (size_t i = 0; i < front.size(); ++i) {
    for (double x : front[i].record.objectives) {
      if (!std::isfinite(x)) failures.push_back(fmt::format("pareto[{}]: non-finite objective", i));
    }
    for (int g = 0; g < 5; ++g) {  // mu1, mu2, k, k2, k3 (vref_max may be +inf: no cap)
      if (!std::isfinite(GainAt(front[i].record.gains, g))) {
        failures.push_back(fmt::format("pareto[{}].gains.{}: not a finite number", i, GainName(g)));
      }
    }
  }
  if (!failures.empty()) {
    finite.passed = false;
    finite.detail = failures.front();
  }
  out.checks.push_back(finite);

  const size_t before = failures.size();
  for (size_t i = 0; i < front.size(); ++i) {
    for (size_t j = 0; j < front.size(); ++j) {
      if (i != j && front[i].record.feasible &&
          Dominates(front[i].record.objectives, front[j].record.objectives)) {
        failures.push_back(fmt::format("pareto: point {} dominates point {}", i, j));
      }
    }
  }
  out.checks.push_back({"non_dominated", failures.size() == before, false, kNoMargin, "",
                        failures.size() == before ? "no front point dominates another"
                                                  : failures[before]});

  const bool hv_ok = std::isfinite(s.hypervolume);
  if (!hv_ok) failures.push_back("hypervolume: not a finite number");
  out.checks.push_back({"hypervolume", hv_ok, false, kNoMargin, "",
                        fmt::format("hypervolume = {}", HumanNumber(s.hypervolume))});

  SanityCheck wall{"wall_time", true, false, spec.max_wall_time_s - s.wall_time_s, "s",
                   fmt::format("wall time {:.1f} s (max {} s)", s.wall_time_s,
                               HumanNumber(spec.max_wall_time_s))};
  if (s.wall_time_s > spec.max_wall_time_s) {
    const std::string text = fmt::format("wall time: {:.1f} s > max {:.1f} s (over by {:.1f} s)",
                                         s.wall_time_s, spec.max_wall_time_s,
                                         s.wall_time_s - spec.max_wall_time_s);
    wall.passed = false;
    if (spec.on_max_wall_time == SanitySpec::OnWallTime::kWarn) {
      wall.warning = true;
      out.warnings.push_back(text + " (sanity.on_max_wall_time = \"warn\": not a failure)");
    } else {
      failures.push_back(text);
    }
  }
  out.checks.push_back(wall);
  if (!failures.empty()) {
    std::string failed;
    for (const SanityCheck& c : out.checks) {
      if (!c.passed && !c.warning) failed += (failed.empty() ? "" : ", ") + c.name;
    }
    AddSkippedPointChecks(spec, true, "the run failed " + failed, &out.checks);
    return out;
  }

  // One feasible point must meet every requirement together.
  long best = -1;
  size_t fewest = SIZE_MAX;
  PointResult best_result;
  for (size_t i = 0; i < front.size(); ++i) {
    if (!front[i].record.feasible) continue;
    PointResult r = CheckPoint(s, spec, front[i]);
    if (r.misses.size() < fewest) {
      fewest = r.misses.size();
      best = static_cast<long>(i);
      best_result = std::move(r);
    }
  }
  out.point = best;
  out.checks.push_back({"feasible_point", best >= 0, false, kNoMargin, "",
                        best >= 0 ? fmt::format("pareto[{}] (evaluation {}) is checked", best,
                                                front[static_cast<size_t>(best)].record.id)
                                  : std::string("no feasible front point")});
  if (best < 0) {
    failures.push_back("pareto: no feasible point");
    AddSkippedPointChecks(spec, false, "no feasible front point", &out.checks);
    return out;
  }
  for (SanityCheck& c : best_result.checks) out.checks.push_back(std::move(c));
  for (const std::string& m : best_result.misses) {
    failures.push_back(fmt::format("thresholds: no front point meets them all; the closest, "
                                   "pareto[{}], has {}", best, m));
  }
  return out;
}

std::vector<std::string> CheckSanity(const TuneSummary& s, const SanitySpec& spec) {
  return CheckSanityDetailed(s, spec).failures;
}

SanitySummary Sanity(const Config& config, const TuneOptions& options) {
  TuneSummary tune = Tune(config, options);
  SanitySummary s = CheckSanityDetailed(tune, config.sanity);
  s.tune = std::move(tune);
  return s;
}

}  // namespace ringtune
