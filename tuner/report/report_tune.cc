// The tune report (ringtune.pareto/1), and the pieces of a tune summary (baseline, front, knee,
// hypervolume, runs) that the compare and sanity reports share through report_common.h.
#include "ringtune/report/report.h"

#include <string>
#include <vector>

#include "tuner/report/report_common.h"

namespace ringtune {

namespace {

nlohmann::json ObjectivesJson(const std::vector<std::string>& names, const std::vector<double>& f) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t i = 0; i < names.size(); ++i) j[names[i]] = f[i];
  return j;
}

nlohmann::json RunJson(const RunSummary& r) {
  return {{"driver", DriverName(r.driver)}, {"algorithm", r.algorithm},
          {"weights", r.weights},           {"start", r.start},
          {"best_value", r.best_value},     {"best_id", r.best_id},
          {"best_gains", GainsJson(r.best_gains)}, {"termination", r.termination},
          {"evaluations", r.evaluations}};
}

}  // namespace

namespace internal {

nlohmann::json ReportedJson(const std::vector<std::string>& names, const std::vector<double>& f) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t i = 0; i < names.size(); ++i) j[names[i]] = ReportedObjective(names[i], f[i]);
  return j;
}

nlohmann::json BaselineJson(const TuneSummary& s) {
  const ScoredEvaluation& b = s.baseline;
  return {{"gains", GainsJson(b.gains)},
          {"objectives", ReportedJson(s.config.tuner.objectives, b.objectives)},
          {"settled", b.settled},
          {"feasible", b.feasible},
          {"aggregate", AggregateJson(b.aggregate)}};
}

nlohmann::json FrontJson(const TuneSummary& s) {
  const std::vector<std::string>& names = s.config.tuner.objectives;
  nlohmann::json front = nlohmann::json::array();
  for (const FrontPoint& p : s.front) {
    front.push_back({{"id", p.record.id},
                     {"gains", GainsJson(p.record.gains)},
                     {"objectives", ReportedJson(names, p.record.objectives)},
                     {"normalized", ObjectivesJson(names, p.normalized)},
                     {"settled", p.record.settled},
                     {"feasible", p.record.feasible},
                     {"violation", p.record.violation},
                     {"dominates_baseline", p.dominates_baseline},
                     {"flags", p.flags}});
  }
  return front;
}

nlohmann::json KneeJson(const TuneSummary& s) {
  if (!s.has_knee()) return nullptr;
  const FrontPoint& k = s.front[s.knee];
  return {{"index", s.knee},
          {"id", k.record.id},
          {"gains", GainsJson(k.record.gains)},
          {"objectives", ReportedJson(s.config.tuner.objectives, k.record.objectives)},
          {"settled", k.record.settled},
          {"rule", "among the feasible front points with the most settled scenarios (here " +
                       std::to_string(k.record.settled) + " of " +
                       std::to_string(s.baseline.scenarios) +
                       ") and, of those, the ones that dominate the baseline if any do, the one "
                       "nearest (Euclidean) to the ideal point 0 in the normalised objective "
                       "space"}};
}

nlohmann::json HypervolumeJson(const TuneSummary& s) {
  const std::vector<std::string>& names = s.config.tuner.objectives;
  std::vector<double> ref_units;
  for (double scale : s.scales) ref_units.push_back(kHypervolumeReference * scale);
  return {{"value", s.hypervolume},
          {"reference_point", std::vector<double>(names.size(), kHypervolumeReference)},
          {"reference_point_units", ObjectivesJson(names, ref_units)},
          {"normalization",
           {{"rule", "f_i / s_i, s_i = the baseline's value of objective i on this batch (1 "
                     "where that value is 0); ideal point 0"},
            {"scales", ObjectivesJson(names, s.scales)}}}};
}

nlohmann::json RunsJson(const TuneSummary& s) {
  nlohmann::json runs = nlohmann::json::array();
  for (const RunSummary& rs : s.runs) runs.push_back(RunJson(rs));
  return runs;
}

}  // namespace internal

using internal::BaselineJson;
using internal::FrontJson;
using internal::HypervolumeJson;
using internal::KneeJson;
using internal::RunsJson;

nlohmann::json TuneReportJson(const TuneSummary& s) {
  const Config& c = s.config;
  const TunerSpec& t = c.tuner;
  nlohmann::json r;
  r["schema"] = "ringtune.pareto/1";
  r["tool"] = ToolJson();
  r["config"] = c.resolved;
  r["seed"] = t.seed;
  r["threads"] = s.threads;
  if (s.ranks > 0) r["ranks"] = s.ranks;
  r["evaluations"] = s.evaluations;
  r["wall_time_s"] = s.wall_time_s;
  r["objectives"] = t.objectives;
  nlohmann::json agg = nlohmann::json::object();
  for (const std::string& name : t.objectives) {
    // settled_fraction is no scenario metric: the share of the batch that settled.
    const int m = MetricIndex(name);
    agg[name] = m < 0 ? std::string("fraction") : AggregationName(c.aggregation.For(m));
  }
  r["aggregation"] = agg;
  nlohmann::json cons = nlohmann::json::array();
  for (const ConstraintSpec& cs : t.constraints) {
    nlohmann::json one = {{"metric", cs.metric}};
    if (cs.has_min) one["min"] = cs.min;
    if (cs.has_max) one["max"] = cs.max;
    cons.push_back(one);
  }
  r["constraints"] = cons;
  r["scenarios"] = s.baseline.scenarios;
  r["warnings"] = s.warnings;
  r["partial"] = s.partial;
  r["stop"] = StopReasonName(s.stop);
  r["baseline"] = BaselineJson(s);
  r["pareto"] = FrontJson(s);
  r["knee"] = KneeJson(s);
  r["hypervolume"] = HypervolumeJson(s);
  r["runs"] = RunsJson(s);
  return r;
}

}  // namespace ringtune
