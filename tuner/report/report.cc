#include "ringtune/report/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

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

namespace {

nlohmann::json ObjectivesJson(const std::vector<std::string>& names, const std::vector<double>& f) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t i = 0; i < names.size(); ++i) j[names[i]] = f[i];
  return j;
}

/// The objective values a report shows: a maximised objective's value itself, not 1 - value.
nlohmann::json ReportedJson(const std::vector<std::string>& names, const std::vector<double>& f) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t i = 0; i < names.size(); ++i) j[names[i]] = ReportedObjective(names[i], f[i]);
  return j;
}

nlohmann::json RunJson(const RunSummary& r) {
  return {{"driver", DriverName(r.driver)}, {"algorithm", r.algorithm},
          {"weights", r.weights},           {"start", r.start},
          {"best_value", r.best_value},     {"best_id", r.best_id},
          {"best_gains", GainsJson(r.best_gains)}, {"termination", r.termination},
          {"evaluations", r.evaluations}};
}

nlohmann::json BaselineJson(const TuneSummary& s) {
  const Evaluation& b = s.baseline;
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

}  // namespace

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
    agg[name] = AggregationName(c.aggregation.For(MetricIndex(name)));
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

namespace {

nlohmann::json ConfiguredJson(const std::vector<std::string>& names, const ConfiguredPoint& p) {
  return {{"gains", GainsJson(p.gains)},
          {"objectives", ReportedJson(names, p.objectives)},
          {"settled", p.settled},
          {"diverged", p.diverged}};
}

nlohmann::json BestJson(const std::vector<std::string>& names, const FamilySummary& f) {
  nlohmann::json best = nlohmann::json::object();
  for (size_t i = 0; i < names.size(); ++i) {
    const double b = i < f.best.size() ? f.best[i] : std::nan("");
    best[names[i]] =
        std::isnan(b) ? nlohmann::json(nullptr) : nlohmann::json(ReportedObjective(names[i], b));
  }
  return best;
}

nlohmann::json VerdictsJson(const CompareSummary& s, const std::vector<std::string>& names,
                            const std::vector<int>& v) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t i = 0; i < names.size(); ++i) j[names[i]] = s.VerdictText(v[i]);
  return j;
}

}  // namespace

nlohmann::json CompareReportJson(const CompareSummary& s) {
  const std::vector<std::string>& names = s.config.tuner.objectives;
  nlohmann::json families = nlohmann::json::array();
  for (const FamilySummary& f : s.families) {
    const TuneSummary& t = f.tuned;
    families.push_back({{"name", f.name},
                        {"configured", ConfiguredJson(names, f.configured)},
                        {"baseline", BaselineJson(t)},
                        {"pareto", FrontJson(t)},
                        {"knee", KneeJson(t)},
                        {"hypervolume", HypervolumeJson(t)},
                        {"best", BestJson(names, f)},
                        {"evaluations", t.evaluations},
                        {"runs", RunsJson(t)},
                        {"search_space", t.config.resolved["tuner"]}});
  }
  nlohmann::json report;
  report["schema"] = "ringtune.compare/1";
  report["tool"] = ToolJson();
  report["config"] = s.config.resolved;
  report["seed"] = s.config.tuner.seed;
  report["budget"] = s.config.tuner.budget;
  report["threads"] = s.threads;
  if (s.ranks > 0) report["ranks"] = s.ranks;
  report["objectives"] = names;
  // Every family has the same normalisation (compare.h).
  report["normalization"] = families[1]["hypervolume"]["normalization"];
  nlohmann::json configured = nlohmann::json::object();
  nlohmann::json hypervolume = nlohmann::json::object();
  for (const FamilySummary& f : s.families) {
    configured[f.name] = ConfiguredJson(names, f.configured);
    hypervolume[f.name] = f.tuned.hypervolume;
  }
  configured["verdict"] = VerdictsJson(s, names, s.configured_verdict);
  hypervolume["winner"] = s.VerdictText(s.hypervolume_verdict);
  report["configured"] = configured;
  report["families"] = families;
  report["tuned_verdict"] = VerdictsJson(s, names, s.tuned_verdict);
  report["hypervolume_verdict"] = hypervolume;
  return report;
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
  out["extremes"] = {{"f1", {x.f1_min, x.f1_max}},
                     {"f2", {x.f2_min, x.f2_max}},
                     {"u_min", {x.u_min.x(), x.u_min.y(), x.u_min.z()}},
                     {"u_max", {x.u_max.x(), x.u_max.y(), x.u_max.z()}}};
  return out;
}

nlohmann::json ScenariosReportJson(const Config& config, const std::vector<ScenarioSpec>& list) {
  nlohmann::json arr = nlohmann::json::array();
  for (const ScenarioSpec& s : list) arr.push_back(ScenarioJson(s));
  return {{"schema", "ringtune.scenarios/1"}, {"config", config.name}, {"scenarios", arr}};
}

namespace {

/// Equal up to the rounding of a trip through the search space (a log-scaled gain comes back
/// within a few ulps: the baseline re-evaluated as evaluation 0 has mu1 = 10.000000000000002).
bool SameGains(const Gains& a, const Gains& b) {
  for (int g = 0; g < kNumGains; ++g) {
    const double x = GainAt(a, g), y = GainAt(b, g);
    if (x == y) continue;
    if (!(std::fabs(x - y) <= 1e-12 * std::max(std::fabs(x), std::fabs(y)))) return false;
  }
  return true;
}

}  // namespace

nlohmann::json SanityBlockJson(const SanitySummary& s) {
  nlohmann::json checks = nlohmann::json::array();
  for (const SanityCheck& c : s.checks) {
    checks.push_back({{"name", c.name},
                      {"passed", c.passed},
                      {"warning", c.warning},
                      {"margin", std::isfinite(c.margin) ? nlohmann::json(c.margin)
                                                         : nlohmann::json(nullptr)},
                      {"unit", c.unit},
                      {"detail", c.detail}});
  }
  nlohmann::json point = nullptr;
  if (s.point >= 0 && static_cast<size_t>(s.point) < s.tune.front.size()) {
    const FrontPoint& p = s.tune.front[static_cast<size_t>(s.point)];
    point = {{"index", s.point},
             {"id", p.record.id},
             {"gains", GainsJson(p.record.gains)},
             {"objectives", ReportedJson(s.tune.config.tuner.objectives, p.record.objectives)},
             {"is_baseline_gains", SameGains(p.record.gains, s.tune.baseline.gains)}};
  }
  return {{"passed", s.passed()},
          {"point", point},
          {"checks", checks},
          {"failures", s.failures},
          {"warnings", s.warnings}};
}

nlohmann::json SanityReportJson(const SanitySummary& s) {
  nlohmann::json r = TuneReportJson(s.tune);
  r["sanity"] = SanityBlockJson(s);
  return r;
}

namespace {

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // XML 1.0 allows no control characters but tab, newline and carriage return.
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          out += '?';
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out;
}

}  // namespace

std::string SanityJunitXml(const SanitySummary& s, const std::string& suite) {
  long failures = 0;
  for (const SanityCheck& c : s.checks) failures += (!c.passed && !c.warning) ? 1 : 0;
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += fmt::format("<testsuites name=\"ringtune sanity\" tests=\"{}\" failures=\"{}\" errors=\"0\" "
                   "time=\"{:.3f}\">\n",
                   s.checks.size(), failures, s.tune.wall_time_s);
  x += fmt::format("  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" "
                   "skipped=\"0\" time=\"{:.3f}\">\n",
                   XmlEscape(suite), s.checks.size(), failures, s.tune.wall_time_s);
  for (const SanityCheck& c : s.checks) {
    const std::string margin =
        std::isfinite(c.margin) ? fmt::format("; margin {} {}", c.margin, c.unit) : "";
    x += fmt::format("    <testcase classname=\"{}\" name=\"{}\" time=\"0\"", XmlEscape(suite),
                     XmlEscape(c.name));
    if (c.passed) {
      x += ">\n      <system-out>" + XmlEscape(c.detail + margin) + "</system-out>\n";
    } else if (c.warning) {
      x += ">\n      <system-out>" + XmlEscape("warning: " + c.detail + margin) +
           "</system-out>\n";
    } else {
      x += ">\n      <failure message=\"" + XmlEscape(c.detail + margin) + "\" type=\"" +
           XmlEscape(c.name) + "\">" + XmlEscape(c.detail + margin) + "</failure>\n";
    }
    x += "    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

// ---------------------------------------------------------------------------------------------
// Text

namespace {

std::string Num(double v, int digits) {
  if (std::isinf(v)) return v > 0 ? "-" : "-inf";
  return digits > 0 ? fmt::format("{:.{}g}", v, digits) : fmt::format("{}", v);
}

std::string ObjectiveHeader(const std::string& name) {
  const char* unit = MetricUnit(name);
  return name + " [" + (unit != nullptr ? unit : "-") + "]";
}

}  // namespace

std::string PointsTable(const std::vector<std::string>& names, const std::vector<PointRow>& rows,
                        int digits) {
  std::vector<std::vector<std::string>> cells;
  std::vector<std::string> header = {"", "id"};
  for (int g = 0; g < kNumGains; ++g) header.push_back(GainName(g));
  for (const std::string& n : names) header.push_back(ObjectiveHeader(n));
  header.push_back("settled");
  cells.push_back(header);
  for (const PointRow& r : rows) {
    std::vector<std::string> c = {r.label, r.id >= 0 ? std::to_string(r.id) : "-"};
    for (int g = 0; g < kNumGains; ++g) c.push_back(Num(GainAt(r.gains, g), digits));
    for (double v : r.objectives) c.push_back(digits > 0 ? Num(v, digits) : fmt::format("{:.6g}", v));
    c.push_back(std::to_string(r.settled) + "/" + std::to_string(r.scenarios));
    cells.push_back(c);
  }
  std::vector<size_t> width(header.size(), 0);
  for (const auto& row : cells) {
    for (size_t i = 0; i < row.size() && i < width.size(); ++i) width[i] = std::max(width[i], row[i].size());
  }
  std::string t;
  for (size_t k = 0; k < cells.size(); ++k) {
    std::string line;
    for (size_t i = 0; i < cells[k].size(); ++i) {
      line += (i == 0 ? "" : i == 2 ? "  " : " ") + fmt::format("{:>{}}", cells[k][i], width[i]);
    }
    const std::string flags = k == 0 ? "flags" : rows[k - 1].flags;
    line += "  " + flags;
    while (!line.empty() && line.back() == ' ') line.pop_back();
    t += line + "\n";
  }
  return t;
}

std::string FrontTable(const TuneSummary& s, int digits) {
  const std::vector<std::string>& names = s.config.tuner.objectives;
  auto row = [&](const std::string& label, const Evaluation& e, bool counted,
                 const std::string& flags) {
    PointRow r;
    r.label = label;
    r.id = counted ? e.id : -1;
    r.gains = e.gains;
    for (size_t i = 0; i < e.objectives.size(); ++i) {
      r.objectives.push_back(ReportedObjective(names[i], e.objectives[i]));
    }
    r.settled = e.settled;
    r.scenarios = e.scenarios;
    r.flags = flags;
    return r;
  };
  std::vector<PointRow> rows;
  rows.push_back(row("base", s.baseline, false, "baseline gains"));
  const size_t shown = std::min<size_t>(s.front.size(), 30);
  for (size_t i = 0; i < s.front.size(); ++i) {
    const FrontPoint& p = s.front[i];
    const bool is_knee = static_cast<int>(i) == s.knee;
    if (i >= shown && !is_knee) continue;
    std::string flags;
    if (is_knee) flags += "knee ";
    if (p.dominates_baseline) flags += "dominates-baseline ";
    if (!p.record.feasible) flags += "infeasible ";
    for (const std::string& f : p.flags) flags += f + " ";
    rows.push_back(row(std::to_string(i), p.record, true, flags));
  }
  std::string t = PointsTable(names, rows, digits);
  if (s.front.size() > shown) {
    t += fmt::format("({} of {} front points shown; all are in the report)\n", shown,
                     s.front.size());
  }
  return t;
}

namespace {

/// "gradient (mu2 = 0, capped)", "damped", "damped_ff (feed-forward)", ...
std::string FamilyLabel(const FamilySummary& f) {
  switch (f.family) {
    case CompareFamily::kGradient: return f.name + " (mu2 = 0, capped)";
    case CompareFamily::kGradientFf: return f.name + " (mu2 = 0, capped, feed-forward)";
    case CompareFamily::kDampedFf: return f.name + " (feed-forward)";
    case CompareFamily::kDamped: break;
  }
  return f.name;
}

}  // namespace

std::string CompareTable(const CompareSummary& s) {
  const std::vector<std::string>& names = s.config.tuner.objectives;
  const size_t n = s.families.size();
  std::string t = fmt::format("{} ({} scenarios):", s.config.name, s.scenarios);
  for (size_t k = 0; k < n; ++k) t += (k ? " vs " : " ") + FamilyLabel(s.families[k]);
  t += "\n";
  auto num = [](double v) { return std::isnan(v) ? std::string("-") : fmt::format("{:.5g}", v); };
  auto header = [&](const std::string& title) {
    std::string h = fmt::format("  -- {} --\n  {:<32}", title, "objective [unit]");
    for (const FamilySummary& f : s.families) h += fmt::format(" {:>22}", f.name);
    return h + fmt::format("   {}\n", "verdict");
  };
  // 1. The configured gains: one gains vector per family, so each column is one design.
  t += header("configured gains");
  for (size_t i = 0; i < names.size(); ++i) {
    t += fmt::format("  {:<32}", ObjectiveHeader(names[i]));
    for (const FamilySummary& f : s.families)
      t += fmt::format(" {:>22}", num(ReportedObjective(names[i], f.configured.objectives[i])));
    t += fmt::format("   {}\n", s.VerdictText(s.configured_verdict[i]));
  }
  // 2. The tuned fronts: per objective, the family's best front value and the evaluation id
  // of the point it comes from. A column joins several points, not one design.
  t += header("best on each tuned front, (id N) = the front point of that value");
  for (size_t i = 0; i < names.size(); ++i) {
    t += fmt::format("  {:<32}", ObjectiveHeader(names[i]));
    for (const FamilySummary& f : s.families) {
      const int k = i < f.best_index.size() ? f.best_index[i] : -1;
      const double b = i < f.best.size() ? f.best[i] : std::nan("");
      std::string cell = num(std::isnan(b) ? b : ReportedObjective(names[i], b));
      if (k >= 0 && !std::isnan(b)) cell += fmt::format(" (id {})", f.tuned.front[k].record.id);
      t += fmt::format(" {:>22}", cell);
    }
    t += fmt::format("   {}\n", s.VerdictText(s.tuned_verdict[i]));
  }
  t += fmt::format("  {:<32}", "hypervolume [-]");
  for (const FamilySummary& f : s.families) t += fmt::format(" {:>22.5g}", f.tuned.hypervolume);
  t += fmt::format("   {}\n", s.VerdictText(s.hypervolume_verdict));
  // 3. One line: the family whose front is best as a whole (the hypervolume, the only
  // measure above that rates a front rather than joined points), and its objective wins.
  auto wins = [&](const std::vector<int>& v, int family) {
    long c = 0;
    for (int w : v) c += w == family ? 1 : 0;
    return c;
  };
  std::string others;
  for (size_t k = 0; k < n; ++k) {
    if (static_cast<int>(k) == s.hypervolume_verdict) continue;
    others += fmt::format("{}{} {:.4g}", others.empty() ? "" : ", ", s.families[k].name,
                          s.families[k].tuned.hypervolume);
  }
  if (s.hypervolume_verdict >= 0) {
    const FamilySummary& w = s.families[s.hypervolume_verdict];
    t += fmt::format(
        "overall: {} (the largest hypervolume, {:.4g}, against {}; best value on {} of {} "
        "objectives after tuning, {} of {} at the configured gains)\n",
        w.name, w.tuned.hypervolume, others, wins(s.tuned_verdict, s.hypervolume_verdict),
        names.size(), wins(s.configured_verdict, s.hypervolume_verdict), names.size());
  } else {
    t += fmt::format("overall: no single family: the largest hypervolumes tie ({})\n", others);
  }
  return t;
}

std::string AggregateTable(const Evaluation& e, const AggregationSpec& agg) {
  std::string t = fmt::format("  {:<22} {:<10} {:>14}  {}\n", "metric", "over batch", "value",
                              "unit");
  for (int i = 0; i < kNumMetrics; ++i) {
    const std::string& name = MetricNames()[i];
    t += fmt::format("  {:<22} {:<10} {:>14.6g}  {}\n", name, AggregationName(agg.For(i)),
                     e.aggregate[i], MetricUnit(name));
  }
  return t;
}

}  // namespace ringtune
