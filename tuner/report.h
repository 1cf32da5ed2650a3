// The tuning run and its JSON Pareto report ("schema": "ringtune.pareto/1").
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tuner/drivers.h"
#include "tuner/problem.h"

namespace ringtune {

struct TuneOutcome {
  std::vector<RunSummary> runs;
  bool partial = false;      ///< interrupted before the drivers finished
  std::string stop;          ///< "", "budget" or "interrupted"
  double wall_time_s = 0.0;
};

/// Runs the configured drivers in order on the problem: NLopt gets the budget less Ceres'
/// share, Ceres (if listed and enabled) min(budget/4, (2n+2)(max_iterations+1)) evaluations,
/// starting from the knee of the archive so far (or the baseline if it runs first).
TuneOutcome RunTune(TuningProblem* problem);

/// The knee rule: the feasible front point nearest (Euclidean) to the ideal point 0 in the
/// normalised objective space; -1 if the front is empty. Index into the archive's entries.
int KneeOf(const TuningProblem& problem);

/// The full report. `threads` and `wall_time_s` are the only fields that depend on the
/// machine rather than on the config and seed.
nlohmann::json BuildReport(const TuningProblem& problem, const TuneOutcome& outcome, int threads);

/// Builds the batch, runs RunTune() without a journal and returns the report: what compare
/// and sanity run. `on_evaluation` (optional) sees every evaluation.
nlohmann::json TuneReport(
    const Config& config, int threads,
    const std::function<void(const TuningProblem&, const EvalRecord&)>& on_evaluation = {});

/// A table of the front for stdout.
std::string FrontTable(const nlohmann::json& report);

}  // namespace ringtune
