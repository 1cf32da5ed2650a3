#include "ringtune/tune/sanity.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace ringtune {

std::vector<std::string> CheckSanity(const TuneSummary& s, const SanitySpec& spec) {
  std::vector<std::string> failures;
  const std::vector<std::string>& names = s.config.tuner.objectives;
  const std::vector<FrontPoint>& front = s.front;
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
  for (size_t i = 0; i < front.size(); ++i) {
    for (size_t j = 0; j < front.size(); ++j) {
      if (i != j && front[i].record.feasible &&
          Dominates(front[i].record.objectives, front[j].record.objectives)) {
        failures.push_back(fmt::format("pareto: point {} dominates point {}", i, j));
      }
    }
  }
  if (!std::isfinite(s.hypervolume)) failures.push_back("hypervolume: not a finite number");
  if (s.wall_time_s > spec.max_wall_time_s) {
    failures.push_back(fmt::format("wall time: {:.1f} s > max {:.1f} s (over by {:.1f} s)",
                                   s.wall_time_s, spec.max_wall_time_s,
                                   s.wall_time_s - spec.max_wall_time_s));
  }
  if (!failures.empty()) return failures;

  // One feasible point must meet every bound together.
  const std::vector<double>& base = s.baseline.objectives;
  auto misses = [&](const FrontPoint& e) {
    std::vector<std::string> m;
    const std::vector<double>& f = e.record.objectives;
    for (const ConstraintSpec& t : spec.thresholds) {
      const size_t k = static_cast<size_t>(
          std::find(names.begin(), names.end(), t.metric) - names.begin());
      const double v = f.at(k);
      if (v > t.max) {
        m.push_back(fmt::format("{} = {:.6g} > {:.6g} (over by {:.6g})", t.metric, v, t.max,
                                v - t.max));
      }
    }
    if (spec.no_worse_than_baseline) {
      for (size_t i = 0; i < f.size(); ++i) {
        if (f[i] > base[i]) {
          m.push_back(fmt::format("{} = {:.6g} is worse than the baseline's {:.6g} (by {:.6g})",
                                  names[i], f[i], base[i], f[i] - base[i]));
        }
      }
    }
    return m;
  };
  long best = -1;
  size_t fewest = SIZE_MAX;
  std::vector<std::string> best_misses;
  for (size_t i = 0; i < front.size(); ++i) {
    if (!front[i].record.feasible) continue;
    const std::vector<std::string> m = misses(front[i]);
    if (m.size() < fewest) {
      fewest = m.size();
      best = static_cast<long>(i);
      best_misses = m;
    }
  }
  if (best < 0) {
    failures.push_back("pareto: no feasible point");
  } else if (!best_misses.empty()) {
    for (const std::string& m : best_misses) {
      failures.push_back(fmt::format("thresholds: no front point meets them all; the closest, "
                                     "pareto[{}], has {}", best, m));
    }
  }
  return failures;
}

SanitySummary Sanity(const Config& config, const TuneOptions& options) {
  SanitySummary s;
  s.tune = Tune(config, options);
  s.failures = CheckSanity(s.tune, config.sanity);
  return s;
}

}  // namespace ringtune
