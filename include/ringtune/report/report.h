/// \file
/// ringtune::report: the only code that writes ringtune's JSON reports, each built from typed
/// values (summaries, evaluations) and never read back. Schemas: ringtune.pareto/1 (tune,
/// sanity), ringtune.compare/1, ringtune.evaluate/1, ringtune.simulate/1, ringtune.scenarios/1.
/// Also the text tables the CLI prints.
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

/// The Pareto report of a tuning run ("ringtune.pareto/1"); `ringtune tune` writes it with
/// WriteFileAtomic(path, report.dump(2) + "\n"). `threads` and `wall_time_s` are the only fields
/// that depend on the machine rather than on the config and seed.
nlohmann::json TuneReportJson(const TuneSummary& summary);
/// The comparison report ("ringtune.compare/1").
nlohmann::json CompareReportJson(const CompareSummary& summary);
/// One gains vector over a batch ("ringtune.evaluate/1"), with per-scenario metrics; `ranks`
/// > 0 (ringtune-mpi) adds "ranks". Tune, compare and sanity reports carry their summary's.
nlohmann::json EvaluateReportJson(const Config& config, const Batch& batch,
                                  const Evaluation& evaluation, int ranks = 0);
/// One line of `evaluate --stdin`: gains, aggregate, settled, diverged.
nlohmann::json EvaluationLineJson(const Evaluation& evaluation);
/// One simulated scenario ("ringtune.simulate/1").
nlohmann::json SimulateReportJson(const Config& config, const SimStatus& status,
                                  const Metrics& metrics, const SeriesExtremes& extremes);
/// A resolved batch ("ringtune.scenarios/1").
nlohmann::json ScenariosReportJson(const Config& config,
                                   const std::vector<ScenarioSpec>& scenarios);

/// A sanity run's report: TuneReportJson(summary.tune) plus a "sanity" block (passed, the
/// checked point, each check with its margin, the failures and the warnings).
nlohmann::json SanityReportJson(const SanitySummary& summary);
/// The "sanity" block alone.
nlohmann::json SanityBlockJson(const SanitySummary& summary);
/// JUnit XML for a sanity run: one \<testsuite\> named `suite`, one \<testcase\> per check (a
/// failed check has a \<failure\>, a warning-only one passes with the warning in
/// \<system-out\>).
std::string SanityJunitXml(const SanitySummary& summary, const std::string& suite);
/// `text` for XML or HTML character data and attribute values: & < > " ' as entities, and each
/// control character but tab, newline and carriage return (which XML 1.0 does not allow) as '?'.
std::string MarkupEscape(const std::string& text);

// --- text ----------------------------------------------------------------------------------

/// Significant digits of numbers in the text tables: kFullPrecision prints gains as the
/// shortest text that reads back to the same double (so a copied row reproduces its
/// objectives exactly) and objectives with 6 significant digits; N > 0 prints both with N.
constexpr int kFullPrecision = 0;
/// The default table of tune and sanity, made to fit 160 columns: gains and objectives with
/// 6 significant digits, each objective's unit on a second header line under its name, and
/// the flags "dominates-baseline" and "baseline gains" written "dom" and "baseline". Every digit is in the report (and `--digits`
/// prints the one-line header at any precision).
constexpr int kCompact = -1;

/// One row of a points table.
struct PointRow {
  std::string label;                ///< first column: "base", the front index, ...
  long id = -1;                     ///< the evaluation id, -1 for none ("-")
  Gains gains;                      ///< the six gains columns
  std::vector<double> objectives;   ///< as reported (a maximised objective's value itself)
  long settled = 0;                 ///< scenarios that settled (the "settled" column: settled/scenarios)
  long scenarios = 0;               ///< scenarios in the batch
  std::string flags;                ///< the last column, e.g. "knee", "diverged:2" ("" for none)
};

/// A table of points: label, id, the six gains, each objective with its unit in the header
/// ("settling_time [s]"), settled ("14/16") and flags. Columns are as wide as their content.
/// With digits = kCompact the units are on a second header line and the flags are shortened.
std::string PointsTable(const std::vector<std::string>& objectives,
                        const std::vector<PointRow>& rows, int digits = kFullPrecision);

/// A table of the front (the baseline, up to 30 points and the knee).
std::string FrontTable(const TuneSummary& summary, int digits = kFullPrecision);
/// The side-by-side compare table (without the report path line).
std::string CompareTable(const CompareSummary& summary);
/// The aggregated metrics of one evaluation, with the aggregation and the unit of each.
std::string AggregateTable(const Evaluation& evaluation, const AggregationSpec& aggregation);
/// Each metric's worst scenario: the one with the largest value (every metric is minimised;
/// the first in batch order on a tie), its index and name, and that value. `names` are the
/// batch's scenario names, in order (evaluation.per_scenario's order).
std::string WorstScenarioTable(const Evaluation& evaluation, const std::vector<std::string>& names);

}  // namespace ringtune
