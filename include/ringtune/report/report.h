// ringtune::report: the only code that writes ringtune's JSON reports, each built from typed
// values (summaries, evaluations) and never read back. Schemas: ringtune.pareto/1 (tune,
// sanity), ringtune.compare/1, ringtune.evaluate/1, ringtune.simulate/1, ringtune.scenarios/1.
// Also the text tables the CLI prints.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ringtune/config/config.h"
#include "ringtune/config/version.h"
#include "ringtune/eval/batch.h"
#include "ringtune/eval/trace.h"
#include "ringtune/config/io.h"
#include "ringtune/tune/compare.h"
#include "ringtune/tune/sanity.h"
#include "ringtune/tune/tune.h"

namespace ringtune {

// --- pieces --------------------------------------------------------------------------------

/// {"metric": "mean" | "max" | "cvar:A", ...} for every metric.
nlohmann::json AggregationJson(const AggregationSpec& a);
/// {"metric": value, ...} from kNumMetrics aggregated values.
nlohmann::json AggregateJson(const std::vector<double>& aggregate);
/// Every metric of MetricNames() by name, plus settled, diverged, termination and t_end.
nlohmann::json MetricsJson(const Metrics& m);

// --- reports -------------------------------------------------------------------------------

/// The Pareto report of a tuning run ("ringtune.pareto/1"). `threads` and `wall_time_s` are
/// the only fields that depend on the machine rather than on the config and seed.
nlohmann::json TuneReportJson(const TuneSummary& summary);
/// The comparison report ("ringtune.compare/1").
nlohmann::json CompareReportJson(const CompareSummary& summary);
/// One gains vector over a batch ("ringtune.evaluate/1"), with per-scenario metrics.
nlohmann::json EvaluateReportJson(const Config& config, const Batch& batch,
                                  const Evaluation& evaluation);
/// One line of `evaluate --stdin`: gains, aggregate, settled, diverged.
nlohmann::json EvaluationLineJson(const Evaluation& evaluation);
/// One simulated scenario ("ringtune.simulate/1").
nlohmann::json SimulateReportJson(const Config& config, const SimStatus& status,
                                  const Metrics& metrics, const SeriesExtremes& extremes);
/// A resolved batch ("ringtune.scenarios/1").
nlohmann::json ScenariosReportJson(const Config& config,
                                   const std::vector<ScenarioSpec>& scenarios);

// --- text ----------------------------------------------------------------------------------

/// A table of the front (the baseline, up to 30 points and the knee).
std::string FrontTable(const TuneSummary& summary);
/// The side-by-side compare table (without the report path line).
std::string CompareTable(const CompareSummary& summary);
/// The aggregated metrics of one evaluation, with the aggregation and the unit of each.
std::string AggregateTable(const Evaluation& evaluation, const AggregationSpec& aggregation);

}  // namespace ringtune
