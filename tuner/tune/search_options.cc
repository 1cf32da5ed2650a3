#include "ringtune/tune/search_options.h"

#include <cmath>
#include <string>

#include "tuner/config/config_io.h"

namespace ringtune {

bool SearchOptions::IsValid(std::string* error) const {
  std::string e;
  auto at_least = [&e](const char* name, double v, double min) {
    if (e.empty() && !(v >= min))
      e = std::string(name) + ": " + ShowNumber(v) + " must be >= " + ShowNumber(min);
  };
  auto positive = [&e](const char* name, double v) {
    if (e.empty() && !(v > 0.0 && std::isfinite(v)))
      e = std::string(name) + ": " + ShowNumber(v) + " must be finite and > 0";
  };
  at_least("refine_batch", refine_batch, 1);
  positive("sigma_start", sigma_start);
  positive("sigma_end", sigma_end);
  if (e.empty() && sigma_end > sigma_start)
    e = "sigma_end: " + ShowNumber(sigma_end) + " must be <= sigma_start (" +
        ShowNumber(sigma_start) + ")";
  positive("sigma_few_parents", sigma_few_parents);
  at_least("screen_draws", screen_draws, 1);
  at_least("max_front", max_front, 1);
  at_least("global_slots", global_slots, 0);
  if (e.empty() && global_slots >= refine_batch)
    e = "global_slots: " + ShowNumber(global_slots) + " must be < refine_batch (" +
        ShowNumber(refine_batch) + ")";
  at_least("global_draws", global_draws, 1);
  at_least("global_finalists", global_finalists, 1);
  at_least("optimism", optimism, 0.0);
  if (e.empty() && !std::isfinite(optimism))
    e = "optimism: " + ShowNumber(optimism) + " must be finite";
  at_least("infeasible_parents", infeasible_parents, 1);
  at_least("surrogate_points", surrogate_points, 1);
  positive("surrogate_floor", surrogate_floor);
  positive("surrogate_clip", surrogate_clip);
  at_least("violation_lag", violation_lag, 0.0);
  if (e.empty() && !std::isfinite(violation_lag))
    e = "violation_lag: " + ShowNumber(violation_lag) + " must be finite";
  positive("excess_clip", excess_clip);
  at_least("feasible_slack", feasible_slack, 0.0);
  if (e.empty() && !std::isfinite(feasible_slack))
    e = "feasible_slack: " + ShowNumber(feasible_slack) + " must be finite";
  at_least("min_spacing", min_spacing, 0.0);
  if (e.empty() && !std::isfinite(min_spacing))
    e = "min_spacing: " + ShowNumber(min_spacing) + " must be finite";
  at_least("relearn_every", relearn_every, 1);
  at_least("scale_probes", scale_probes, 1);
  at_least("nlopt_max_restarts", nlopt_max_restarts, 0);
  if (error != nullptr) *error = e;
  return e.empty();
}

}  // namespace ringtune
