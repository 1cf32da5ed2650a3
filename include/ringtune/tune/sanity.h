/// \file
/// ringtune sanity as a library call: a small tuning run that passes or fails, for CI.
///
/// It passes only if the summary is sound (finite objectives and gains, a non-dominated front,
/// a finite hypervolume, within sanity.max_wall_time_s unless that limit only warns) and one
/// feasible front point meets every requirement together: each sanity.thresholds bound, with
/// sanity.no_worse_than_baseline no worse than the baseline on each objective, and with
/// sanity.min_improvement > 0 better than the baseline by at least that much (normalised) on
/// one objective. That last check is what makes a gate fail when the search cannot improve on
/// the baseline: the baseline, re-evaluated as the search's first point, never passes it.
#pragma once

#include <string>
#include <vector>

#include "ringtune/tune/tune.h"

namespace ringtune {

/// One check of a sanity run, as the report's "sanity" block and the JUnit file show it.
struct SanityCheck {
  std::string name;     ///< e.g. "finite", "wall_time", "threshold:saturation_duration"
  bool passed = true;   ///< the check held
  bool warning = false;  ///< failed, but configured to warn only (it does not fail the run)
  /// How far inside its bound the checked value is (negative: outside), in `unit`; NaN for
  /// a check without a numeric bound.
  double margin = 0.0;
  std::string unit;     ///< the unit of `margin` ("s", "m", "normalised", ...; "" without one)
  std::string detail;   ///< one line: what was checked and the value found (or why not run)
  /// Not run: an earlier failure (an unsound run, no feasible point) left it nothing to check.
  /// Then passed and warning are false and margin is NaN; a skipped check fails no run.
  bool skipped = false;
};

/// The result of Sanity(): the tuning run and its checks (SanityReportJson() and
/// SanityJunitXml() in ringtune/report/report.h).
struct SanitySummary {
  TuneSummary tune;  ///< the tuning run the checks were made on
  /// Each failed check and by how much it failed; empty when the run passes.
  std::vector<std::string> failures;
  /// Failed checks configured to warn only (sanity.on_max_wall_time = "warn").
  std::vector<std::string> warnings;
  /// Every configured check in the order they are made, passed, failed or skipped (the
  /// point checks are skipped when the run is unsound or has no feasible point).
  std::vector<SanityCheck> checks;
  /// Index into tune.front of the point the point checks were made on: the passing point, or
  /// when none passes the one closest to passing; -1 when there is no feasible point (or the
  /// run is unsound, in which case the point checks are not made).
  long point = -1;

  /// True if no check failed (warnings do not fail).
  bool passed() const { return failures.empty(); }
};

/// The checks above on a tuning summary (summary.tune is not set).
SanitySummary CheckSanityDetailed(const TuneSummary& summary, const SanitySpec& spec);

/// The failure messages of CheckSanityDetailed().
std::vector<std::string> CheckSanity(const TuneSummary& summary, const SanitySpec& spec);

/// Tune(config, options), then the checks above against config.sanity. Throws what Tune()
/// throws; a failed check is not an exception (see passed()).
SanitySummary Sanity(const Config& config, const TuneOptions& options = {});

}  // namespace ringtune
