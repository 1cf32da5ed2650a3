// ringtune sanity as a library call: a small tuning run that passes or fails, for CI.
//
// It passes only if the summary is sound (finite objectives and gains, a non-dominated front,
// a finite hypervolume, within sanity.max_wall_time_s) and one feasible front point meets
// every sanity.thresholds bound (and, with sanity.no_worse_than_baseline, is no worse than the
// baseline on each objective).
#pragma once

#include <string>
#include <vector>

#include "ringtune/tune/tune.h"

namespace ringtune {

struct SanitySummary {
  TuneSummary tune;
  /// Each failed check and by how much it failed; empty when the run passes.
  std::vector<std::string> failures;

  bool passed() const { return failures.empty(); }
};

/// The checks above on a tuning summary.
std::vector<std::string> CheckSanity(const TuneSummary& summary, const SanitySpec& spec);

/// Tune(config, options), then CheckSanity() against config.sanity.
SanitySummary Sanity(const Config& config, const TuneOptions& options = {});

}  // namespace ringtune
