// The JSON pieces of metrics (aggregation, aggregate, one scenario's metrics), and the reports
// of one gains vector over a batch (ringtune.evaluate/1 and evaluate --stdin's lines), of one
// simulated scenario (ringtune.simulate/1) and of a resolved batch (ringtune.scenarios/1).
#include "ringtune/report/report.h"

#include "ringtune/eval/scenarios.h"

namespace ringtune {

nlohmann::json AggregationJson(const AggregationSpec& a) {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < kNumMetrics; ++i) j[MetricNames()[i]] = AggregationName(a.For(i));
  return j;
}

nlohmann::json AggregateJson(const std::vector<double>& aggregate) {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < kNumMetrics; ++i) j[MetricNames()[i]] = aggregate[i];
  return j;
}

nlohmann::json MetricsJson(const Metrics& m) {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < kNumMetrics; ++i) j[MetricNames()[i]] = MetricAt(m, i);
  j["settled"] = m.settled;
  j["diverged"] = m.diverged;
  j["termination"] = TerminationName(m.termination);
  j["t_end"] = m.t_end;
  return j;
}

nlohmann::json EvaluationLineJson(const Evaluation& e) {
  nlohmann::json result;
  result["gains"] = GainsJson(e.gains);
  result["aggregate"] = AggregateJson(e.aggregate);
  result["settled"] = e.settled;
  result["diverged"] = e.diverged;
  return result;
}

nlohmann::json EvaluateReportJson(const Config& config, const Batch& batch, const Evaluation& e,
                                  int ranks) {
  nlohmann::json out;
  if (ranks > 0) out["ranks"] = ranks;
  out["schema"] = "ringtune.evaluate/1";
  out["tool"] = ToolJson();
  out["config"] = config.resolved;
  out["gains"] = GainsJson(e.gains);
  out["scenarios"] = batch.size();
  out["aggregation"] = AggregationJson(config.aggregation);
  out["aggregate"] = AggregateJson(e.aggregate);
  out["settled"] = e.settled;
  out["diverged"] = e.diverged;
  nlohmann::json per = nlohmann::json::array();
  for (size_t i = 0; i < e.per_scenario.size(); ++i) {
    nlohmann::json m = MetricsJson(e.per_scenario[i]);
    m["name"] = batch.scenarios()[i].name;
    per.push_back(m);
  }
  out["per_scenario"] = per;
  return out;
}

nlohmann::json SimulateReportJson(const Config& config, const SimStatus& status,
                                  const Metrics& m, const SeriesExtremes& x) {
  nlohmann::json out;
  out["schema"] = "ringtune.simulate/1";
  out["tool"] = ToolJson();
  out["config"] = config.resolved;
  out["termination"] = TerminationName(status.termination);
  out["steps"] = status.steps;
  out["metrics"] = MetricsJson(m);
  // A pair no finite sample gave (the run diverged first) is [0, 0]: every entry is a number,
  // and termination and metrics.diverged say why.
  auto pair = [](double lo, double hi) {
    return SeriesExtremes::Seen(lo, hi) ? nlohmann::json{lo, hi} : nlohmann::json{0.0, 0.0};
  };
  nlohmann::json u_min = nlohmann::json::array(), u_max = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) {
    const nlohmann::json p = pair(x.u_min[i], x.u_max[i]);
    u_min.push_back(p[0]);
    u_max.push_back(p[1]);
  }
  out["extremes"] = {{"f1", pair(x.f1_min, x.f1_max)},
                     {"f2", pair(x.f2_min, x.f2_max)},
                     {"u_min", u_min},
                     {"u_max", u_max}};
  return out;
}

nlohmann::json ScenariosReportJson(const Config& config, const std::vector<ScenarioSpec>& list) {
  nlohmann::json arr = nlohmann::json::array();
  for (const ScenarioSpec& s : list) arr.push_back(ScenarioJson(s));
  return {{"schema", "ringtune.scenarios/1"}, {"config", config.name}, {"scenarios", arr}};
}

}  // namespace ringtune
