// ringtune html REPORT [--out FILE] [--force] [--traces knee,baseline,ID,...] [--threads N]
//
// Writes one self-contained HTML page for a Pareto report (tune, sanity --out) or a compare
// report: the pinned plotly.js and d3 bundles, the page's own script and the report's points,
// all inline, so that the page opens from disk with no network. The page draws parallel
// coordinates over the gains and objectives (SVG, with d3) and a scatter matrix of the
// objectives (plotly), linked by brushing, and a card per point (tuner/cli/html/page.js).
//
// Gains are embedded as the report's own number text (nlohmann's shortest round-trip form, the
// form the report was written in), so the card shows them bit for bit. For a Pareto report the
// command also evaluates every front point and the baseline on the report's config (one
// Batch) for the card's per-scenario metrics, and simulates the base scenario of the points
// --traces names for their ring-error and saturation traces. For a compare report it does the
// same per family, on the family's config (FamilyConfig of the report's config), with the
// traces of each family's knee and baseline.
#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "ringtune/config/io.h"
#include "ringtune/config/json.h"
#include "ringtune/core/simulate.h"
#include "ringtune/eval/batch.h"
#include "ringtune/eval/plant.h"
#include "ringtune/eval/scenarios.h"
#include "ringtune/report/report.h"
#include "ringtune/objectives/metrics.h"
#include "ringtune/tune/compare.h"
#include "ringtune/tune/problem.h"
#include "tuner/cli/cli.h"
#include "tuner/cli/commands.h"
#include "tuner/cli/html/assets.h"
#include "tuner/cli/pick.h"

namespace ringtune {

namespace {

/// The most samples of one embedded trace.
constexpr long kMaxTraceSamples = 2000;

struct HtmlOptions {
  std::string report;
  std::string out;
  bool force = false;
  std::string traces = "knee,baseline";
  bool traces_given = false;
  int threads = 0;
};

[[noreturn]] void Bad(const std::string& path, const std::string& what) {
  throw UsageError("html: report '" + path + "': " + what);
}

/// REPORT's text, read once and bounded (a pipe, a device or an oversized file cannot take
/// more than kMaxJsonInputBytes of memory).
std::string ReadText(const std::string& path) {
  try {
    return ReadInputFile(path, "html: cannot read REPORT '" + path + "': ");
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
}

/// `p[key]` when it is a boolean, `fallback` when p has no such key; a refusal otherwise.
bool BoolOr(const std::string& path, const nlohmann::json& p, const std::string& where,
            const char* key, bool fallback) {
  if (!p.contains(key)) return fallback;
  const nlohmann::json& v = p.at(key);
  if (!v.is_boolean()) Bad(path, where + key + ": " + Clip(v.dump()) + " must be true or false");
  return v.get<bool>();
}

/// REPORT with ".json" replaced by ".html" (or ".html" appended).
std::string DefaultOut(const std::string& report) {
  const std::string ext = ".json";
  if (report.size() > ext.size() && report.compare(report.size() - ext.size(), ext.size(), ext) == 0) {
    return report.substr(0, report.size() - ext.size()) + ".html";
  }
  return report + ".html";
}

/// A point's gains as the report's number text: {"mu1": "10.0", ..., "vref_max": "null"}.
nlohmann::json GainsText(const std::string& path, const nlohmann::json& gains,
                         const std::string& where) {
  if (!gains.is_object()) Bad(path, where + ": not an object");
  nlohmann::json out = nlohmann::json::object();
  for (int g = 0; g < kNumGains; ++g) {
    const std::string name = GainName(g);
    if (!gains.contains(name)) Bad(path, where + "." + name + ": missing");
    const nlohmann::json& v = gains.at(name);
    if (!v.is_number() && !v.is_null()) Bad(path, where + "." + name + ": not a number or null");
    out[name] = v.dump();
  }
  return out;
}

const nlohmann::json& At(const std::string& path, const nlohmann::json& j, const std::string& where,
                         const std::string& key) {
  if (!j.is_object() || !j.contains(key)) Bad(path, where + key + ": missing");
  return j.at(key);
}

/// The gains the search varies, with their bounds: [{name, min, max, log}], registry order.
nlohmann::json SearchedGains(const std::string& path, const nlohmann::json& tuner,
                             const std::string& where) {
  const nlohmann::json& bounds = At(path, tuner, where, "bounds");
  const nlohmann::json fixed = tuner.contains("fixed") ? tuner.at("fixed") : nlohmann::json::object();
  nlohmann::json out = nlohmann::json::array();
  for (int g = 0; g < kNumGains; ++g) {
    const std::string name = GainName(g);
    if (!bounds.is_object() || !bounds.contains(name)) continue;
    const nlohmann::json& b = bounds.at(name);
    const std::string w = where + "bounds." + name;
    if (!b.is_object() || !b.contains("min") || !b.contains("max") || !b.at("min").is_number() ||
        !b.at("max").is_number()) {
      Bad(path, w + ": not an object with numbers min and max");
    }
    const bool log = b.contains("log") && b.at("log").is_boolean() && b.at("log").get<bool>();
    out.push_back({{"name", name},
                   {"min", b.at("min")},
                   {"max", b.at("max")},
                   {"log", log},
                   {"fixed", fixed.is_object() && fixed.contains(name)}});
  }
  return out;
}

/// One front point (or a baseline, index -1) for the page.
nlohmann::json PagePoint(const std::string& path, const nlohmann::json& p,
                         const std::vector<std::string>& objectives, const std::string& where,
                         int family, long index) {
  nlohmann::json out;
  out["family"] = family;
  out["index"] = index;
  out["id"] = index < 0 ? nlohmann::json(nullptr) : At(path, p, where, "id");
  out["gains"] = GainsText(path, At(path, p, where, "gains"), where + "gains");
  nlohmann::json obj = nlohmann::json::array();
  const nlohmann::json& o = At(path, p, where, "objectives");
  for (const std::string& n : objectives) {
    const nlohmann::json& v = At(path, o, where + "objectives.", n);
    if (!v.is_number()) Bad(path, where + "objectives." + n + ": not a number");
    obj.push_back(v);
  }
  out["objectives"] = obj;
  const nlohmann::json& settled = At(path, p, where, "settled");
  if (!settled.is_number_integer()) Bad(path, where + "settled: not an integer");
  out["settled"] = settled;
  out["feasible"] = BoolOr(path, p, where, "feasible", true);
  out["dominates_baseline"] = BoolOr(path, p, where, "dominates_baseline", false);
  out["violation"] = p.contains("violation") && p.at("violation").is_number() ? p.at("violation")
                                                                              : nlohmann::json(0.0);
  out["flags"] = p.contains("flags") && p.at("flags").is_array() ? p.at("flags")
                                                                 : nlohmann::json::array();
  return out;
}

std::vector<std::string> ObjectiveNames(const std::string& path, const nlohmann::json& doc) {
  const nlohmann::json& names = At(path, doc, "", "objectives");
  if (!names.is_array() || names.empty()) Bad(path, "objectives: not a non-empty array");
  std::vector<std::string> out;
  for (const auto& n : names) {
    if (!n.is_string()) Bad(path, "objectives: not an array of names");
    out.push_back(n.get<std::string>());
  }
  return out;
}

std::string UnitOf(const std::string& name) {
  if (name == "settled_fraction") return "";
  return MetricIndex(name) >= 0 ? MetricUnit(name) : "";
}

/// The base-scenario trace of `gains`: time, ring error and the saturation ratio
/// max_i |ud_i| / ubar_i (above 1: saturated), every stride-th sample, where the stride keeps
/// the trace within kMaxTraceSamples; the ratio is the largest over the stride's samples.
nlohmann::json Trace(const Config& config, const Gains& gains) {
  const Plant plant = MakePlant(config, BaseScenario(config));
  const long steps = plant.sim.Steps();
  const long stride = std::max<long>(1, (steps + kMaxTraceSamples) / kMaxTraceSamples);
  std::vector<double> t, e, sat;
  double window = 0.0;
  const Vec3 ubar = plant.controller.ubar;
  const SimStatus status = Simulate(plant, gains, [&](const Sample& s) {
    double r = 0.0;
    for (int i = 0; i < 3; ++i) r = std::max(r, std::abs(s.out.ud[i]) / ubar[i]);
    window = std::max(window, r);
    if (s.k % stride == 0) {
      t.push_back(s.t);
      e.push_back(s.ring_error);
      sat.push_back(window);
      window = 0.0;
    }
  });
  nlohmann::json out;
  out["t"] = t;
  out["ring_error"] = e;
  out["saturation"] = sat;
  out["stride"] = stride;
  out["dt"] = plant.sim.dt;
  out["scenario"] = BaseScenario(config).name;
  out["termination"] = TerminationName(status.termination);
  return out;
}

/// A point's per-scenario rows for its card: per scenario, the kNumMetrics metrics, then
/// settled and diverged. Counts the point in *mismatched if its evaluation's value of an
/// objective differs from `reported` (the report's value, objectives order).
nlohmann::json PerScenario(const Evaluation& e, const std::vector<std::string>& objectives,
                           const std::vector<double>& reported, long* mismatched) {
  nlohmann::json rows = nlohmann::json::array();
  for (const Metrics& m : e.per_scenario) {
    nlohmann::json row = nlohmann::json::array();
    for (int k = 0; k < kNumMetrics; ++k) row.push_back(MetricAt(m, k));
    row.push_back(m.settled);
    row.push_back(m.diverged);
    rows.push_back(row);
  }
  for (size_t k = 0; k < objectives.size() && k < reported.size(); ++k) {
    if (TunerMetricIndex(objectives[k]) >= 0 &&
        ReportedObjectiveOf(e, objectives[k]) != reported[k]) {
      ++*mismatched;
      break;
    }
  }
  return rows;
}

/// The page's warning (also on stderr) when `mismatched` of `total` points evaluate to other
/// objective values than their report holds.
std::string MismatchWarning(long mismatched, long total) {
  const std::string warning = fmt::format(
      "{} of {} points evaluate to other objective values on the report's config than the "
      "report holds (a report of another build?); the card's per-scenario metrics are this "
      "build's", mismatched, total);
  std::fprintf(stderr, "ringtune: html: warning: %s\n", warning.c_str());
  return warning;
}

/// The Pareto report's page data: points, per-scenario metrics and traces.
nlohmann::json ParetoData(const HtmlOptions& o, const std::string& text,
                          const nlohmann::json& doc) {
  const PointReport report = ParsePointReport(text, o.report);  // checks the report's points
  const std::vector<std::string>& objectives = report.objectives;
  nlohmann::json data;
  data["kind"] = "pareto";
  nlohmann::json family;
  family["name"] = At(o.report, report.config, "config.", "name");
  family["gains"] = SearchedGains(o.report, At(o.report, report.config, "config.", "tuner"),
                                  "config.tuner.");
  family["baseline"] = PagePoint(o.report, doc.at("baseline"), objectives, "baseline.", 0, -1);
  family["knee"] = report.knee >= 0 ? nlohmann::json(report.knee) : nlohmann::json(nullptr);
  family["hypervolume"] = doc.contains("hypervolume") ? doc.at("hypervolume") : nlohmann::json();
  data["families"] = nlohmann::json::array({family});
  nlohmann::json points = nlohmann::json::array();
  const nlohmann::json& front = doc.at("pareto");
  for (size_t i = 0; i < front.size(); ++i) {
    points.push_back(PagePoint(o.report, front[i], objectives, fmt::format("pareto[{}].", i), 0,
                               static_cast<long>(i)));
  }

  // Per-scenario metrics of every front point and the baseline, on the report's config.
  const Config config = ConfigFromReport(report, {}, nullptr);
  const Batch batch(config);
  std::vector<Gains> list;
  for (const ReportPoint& p : report.front) list.push_back(p.gains);
  list.push_back(report.baseline.gains);
  const int threads = o.threads > 0 ? o.threads : DefaultThreads();
  const std::vector<Evaluation> evals = EvaluateEach(batch, config.aggregation, list, threads);
  nlohmann::json scenarios = nlohmann::json::array();
  for (const ScenarioSpec& s : batch.scenarios()) scenarios.push_back(s.name);
  data["scenarios"] = scenarios;
  long mismatched = 0;
  auto per_scenario = [&](const Evaluation& e, const ReportPoint& p) {
    return PerScenario(e, objectives, p.objectives, &mismatched);
  };
  for (size_t i = 0; i < report.front.size(); ++i) {
    points[i]["per_scenario"] = per_scenario(evals[i], report.front[i]);
  }
  family["baseline"]["per_scenario"] = per_scenario(evals.back(), report.baseline);
  data["families"][0]["baseline"] = family["baseline"];
  if (mismatched > 0) {
    data["warning"] = MismatchWarning(mismatched, static_cast<long>(list.size()));
  }
  data["points"] = points;

  // Traces of the base scenario.
  nlohmann::json traces = nlohmann::json::array();
  std::vector<std::string> seen;
  std::stringstream ss(o.traces);
  for (std::string item; std::getline(ss, item, ',');) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty()) continue;
    PointSelector s;
    s.point = item;
    if (item == "knee" && report.knee < 0 && !o.traces_given) continue;  // the default
    const ReportPoint* p = nullptr;
    try {
      p = &SelectOnePoint(report, s);
    } catch (const UsageError& e) {
      throw UsageError(std::string("--traces: ") + e.what());
    }
    const std::string key = p->index < 0 ? "baseline" : std::to_string(p->id);
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
    seen.push_back(key);
    Config c = config;
    c.gains = p->gains;
    nlohmann::json t = Trace(c, p->gains);
    t["point"] = p->index < 0 ? nlohmann::json("baseline") : nlohmann::json(p->index);
    t["family"] = 0;
    t["label"] = p->index < 0 ? std::string("baseline")
                              : fmt::format("id {}{}", p->id, p->knee ? " (knee)" : "");
    traces.push_back(t);
  }
  data["traces"] = traces;
  return data;
}

/// The family `name` names (CompareFamilyName), or a refusal naming `where`.
CompareFamily FamilyNamed(const std::string& path, const std::string& name, const std::string& where) {
  for (const CompareFamily f : {CompareFamily::kGradient, CompareFamily::kDamped,
                                CompareFamily::kDampedFf, CompareFamily::kGradientFf}) {
    if (name == CompareFamilyName(f)) return f;
  }
  Bad(path, where + ": '" + Clip(name) +
                "' is not a family of compare.families (gradient, damped, damped_ff, gradient_ff)");
}

/// The compare report's page data: each family's front, baseline and knee, and, evaluated on
/// the family's config (FamilyConfig of the report's config), every point's per-scenario
/// metrics and the base-scenario traces of each family's knee and baseline.
nlohmann::json CompareData(const HtmlOptions& o, const nlohmann::json& doc,
                           const std::vector<std::string>& objectives) {
  if (o.traces_given) {
    throw UsageError("--traces: traces are drawn for a Pareto report (of tune or sanity --out); '" +
                     o.report + "' is a compare report");
  }
  nlohmann::json data;
  data["kind"] = "compare";
  Config config;
  try {
    config = ParseConfig(At(o.report, doc, "", "config").dump(), "report '" + o.report + "' config");
  } catch (const ConfigError& e) {
    throw UsageError(std::string("html: ") + e.what());
  }
  const nlohmann::json& families = At(o.report, doc, "", "families");
  if (!families.is_array() || families.empty()) Bad(o.report, "families: not a non-empty array");
  const int threads = o.threads > 0 ? o.threads : DefaultThreads();
  nlohmann::json fams = nlohmann::json::array();
  nlohmann::json points = nlohmann::json::array();
  nlohmann::json traces = nlohmann::json::array();
  long mismatched = 0, evaluated = 0;
  for (size_t f = 0; f < families.size(); ++f) {
    const std::string where = fmt::format("families[{}].", f);
    const nlohmann::json& fam = families[f];
    nlohmann::json out;
    const nlohmann::json& name = At(o.report, fam, where, "name");
    if (!name.is_string()) Bad(o.report, where + "name: not a string");
    out["name"] = name;
    const Config family_config =
        FamilyConfig(config, FamilyNamed(o.report, name.get<std::string>(), where + "name"));
    const Batch batch(family_config);
    out["scenarios"] = static_cast<long>(batch.scenarios().size());
    if (f == 0) {
      nlohmann::json scenarios = nlohmann::json::array();
      for (const ScenarioSpec& s : batch.scenarios()) scenarios.push_back(s.name);
      data["scenarios"] = scenarios;
    }
    out["gains"] = SearchedGains(o.report, At(o.report, fam, where, "search_space"),
                                 where + "search_space.");
    const nlohmann::json& baseline = At(o.report, fam, where, "baseline");
    out["baseline"] = PagePoint(o.report, baseline, objectives, where + "baseline.",
                                static_cast<int>(f), -1);
    const nlohmann::json& front = At(o.report, fam, where, "pareto");
    if (!front.is_array()) Bad(o.report, where + "pareto: not an array");
    const nlohmann::json& knee = At(o.report, fam, where, "knee");
    out["knee"] = nullptr;
    if (!knee.is_null()) {
      const nlohmann::json& k = At(o.report, knee, where + "knee.", "index");
      if (!k.is_number_integer() || k.get<long>() < 0 ||
          k.get<long>() >= static_cast<long>(front.size())) {
        Bad(o.report, where + "knee.index: not an index into " + where + "pareto");
      }
      out["knee"] = k;
    }
    out["hypervolume"] = fam.contains("hypervolume") ? fam.at("hypervolume") : nlohmann::json();

    // The family's points, then its baseline: their gains, evaluated on the family's batch.
    std::vector<nlohmann::json> page_points;
    std::vector<Gains> list;
    for (size_t i = 0; i < front.size(); ++i) {
      const std::string w = where + fmt::format("pareto[{}].", i);
      page_points.push_back(PagePoint(o.report, front[i], objectives, w, static_cast<int>(f),
                                      static_cast<long>(i)));
      list.push_back(GainsFromJson(At(o.report, front[i], w, "gains"), family_config.gains,
                                   "report '" + o.report + "' " + w + "gains"));
    }
    list.push_back(GainsFromJson(At(o.report, baseline, where + "baseline.", "gains"),
                                 family_config.gains,
                                 "report '" + o.report + "' " + where + "baseline.gains"));
    page_points.push_back(out["baseline"]);
    const std::vector<Evaluation> evals =
        EvaluateEach(batch, family_config.aggregation, list, threads);
    evaluated += static_cast<long>(list.size());
    for (size_t i = 0; i < page_points.size(); ++i) {
      std::vector<double> reported;
      for (const auto& v : page_points[i].at("objectives")) reported.push_back(v.get<double>());
      page_points[i]["per_scenario"] = PerScenario(evals[i], objectives, reported, &mismatched);
    }
    out["baseline"] = page_points.back();
    page_points.pop_back();
    for (nlohmann::json& p : page_points) points.push_back(std::move(p));

    // The base-scenario traces of the family's knee and baseline.
    std::vector<std::pair<nlohmann::json, size_t>> traced;  // (point key, index into list)
    if (!out["knee"].is_null()) traced.emplace_back(out["knee"], out["knee"].get<size_t>());
    traced.emplace_back("baseline", list.size() - 1);
    for (const auto& [key, index] : traced) {
      Config c = family_config;
      c.gains = list[index];
      nlohmann::json t = Trace(c, list[index]);
      t["point"] = key;
      t["family"] = static_cast<int>(f);
      traces.push_back(t);
    }
    fams.push_back(out);
  }
  if (mismatched > 0) data["warning"] = MismatchWarning(mismatched, evaluated);
  data["families"] = fams;
  data["points"] = points;
  data["traces"] = traces;
  if (doc.contains("hypervolume_verdict")) data["hypervolume_verdict"] = doc.at("hypervolume_verdict");
  return data;
}

/// JSON text that is safe inside a <script> element: every "<" (which JSON has only inside
/// strings) is written "\u003c", the same string, so that no "</script", "<!--" or "<script"
/// in a name or a description can end the element or change how the HTML parser reads it.
std::string ScriptSafeJson(const nlohmann::json& j) {
  const std::string text = j.dump(-1, ' ', true);
  std::string out;
  out.reserve(text.size() + 64);
  for (const char c : text) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

/// Script text with every "</script" (any case) written "<\/script", which a script reads the
/// same (in a string, a regular expression or a comment) and the HTML parser does not end at.
std::string InlineScript(const char* text) {
  std::string s(text);
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<' && i + 7 < s.size() && s[i + 1] == '/') {
      std::string word = s.substr(i + 2, 6);
      std::transform(word.begin(), word.end(), word.begin(), ::tolower);
      if (word == "script") {
        out += "<\\/";
        ++i;
        continue;
      }
    }
    out += s[i];
  }
  return out;
}

int Run(const HtmlOptions& o) {
  const std::string out = o.out.empty() ? DefaultOut(o.report) : o.out;
  CheckOutputPath(out, {o.report}, "--out");
  struct stat st {};
  if (!o.force && ::lstat(out.c_str(), &st) == 0) {
    throw UsageError("html: '" + out + "' exists; use --force to replace it (or --out FILE)");
  }
  CheckWritable(out, {o.report}, "--out");

  const std::string text = ReadText(o.report);
  nlohmann::json doc;
  try {
    doc = ParseJsonText(text, "html: report '" + o.report + "'");
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
  if (!doc.is_object()) Bad(o.report, "not a JSON object");
  const std::string schema =
      doc.contains("schema") && doc.at("schema").is_string() ? doc.at("schema").get<std::string>()
                                                             : "";
  const std::vector<std::string> objectives =
      schema == "ringtune.compare/1" || schema == "ringtune.pareto/1"
          ? ObjectiveNames(o.report, doc)
          : std::vector<std::string>{};
  nlohmann::json data;
  if (schema == "ringtune.pareto/1") {
    data = ParetoData(o, text, doc);
  } else if (schema == "ringtune.compare/1") {
    data = CompareData(o, doc, objectives);
  } else {
    Bad(o.report, "schema is '" + Clip(schema) + "', not ringtune.pareto/1 (the report of "
                  "`ringtune tune` or `ringtune sanity --out`) or ringtune.compare/1 (of "
                  "`ringtune compare`)");
  }
  data["report"] = o.report;
  nlohmann::json objs = nlohmann::json::array();
  for (const std::string& n : objectives) objs.push_back({{"name", n}, {"unit", UnitOf(n)}});
  data["objectives"] = objs;
  nlohmann::json metrics = nlohmann::json::array();
  for (int k = 0; k < kNumMetrics; ++k) {
    metrics.push_back({{"name", MetricNames()[k]}, {"unit", MetricUnit(MetricNames()[k])}});
  }
  data["metrics"] = metrics;
  nlohmann::json gain_names = nlohmann::json::array();
  for (int g = 0; g < kNumGains; ++g) gain_names.push_back(GainName(g));
  data["gain_names"] = gain_names;
  data["scenarios_total"] = doc.contains("scenarios") ? doc.at("scenarios") : nlohmann::json();
  if (doc.contains("normalization")) data["normalization"] = doc.at("normalization");
  if (doc.contains("tool")) data["tool"] = doc.at("tool");

  std::string page;
  page.reserve(std::strlen(kPlotlyJs) + std::strlen(kD3Js) + text.size() + (1 << 20));
  page += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>ringtune: ";
  page += MarkupEscape(o.report);
  page += "</title>\n<style>\n";
  page += kPageCss;
  page += "</style>\n<script>\n";
  page += InlineScript(kPlotlyJs);
  page += "\n</script>\n<script>\n";
  page += InlineScript(kD3Js);
  page += "\n</script>\n</head>\n<body>\n";
  page += kPageBody;
  page += "<script type=\"application/json\" id=\"ringtune-data\">";
  page += ScriptSafeJson(data);
  page += "</script>\n<script>\n";
  page += InlineScript(kPageJs);
  page += "\n</script>\n</body>\n</html>\n";
  WriteFileAtomic(out, page);
  std::fprintf(stderr, "html: %zu front points of %s -> %s (%.1f MiB)\n", data["points"].size(),
               o.report.c_str(), out.c_str(), static_cast<double>(page.size()) / (1 << 20));
  return kExitOk;
}

}  // namespace

void AddHtmlCommand(CLI::App* app, int* status) {
  auto o = std::make_shared<HtmlOptions>();
  CLI::App* cmd = app->add_subcommand(
      "html", "Write a self-contained interactive HTML view of a tune, sanity or compare report");
  cmd->add_option("REPORT", o->report, "A Pareto report (of tune, or sanity --out) or a compare report")
      ->required();
  cmd->add_option("--out", o->out, "The page (default: REPORT with .html for .json)");
  cmd->add_flag("--force", o->force, "Replace the page if it exists");
  CLI::Option* traces = cmd->add_option(
      "--traces", o->traces,
      "Points whose base-scenario ring error and saturation the page embeds: knee, baseline or "
      "evaluation ids, comma-separated (default knee,baseline; Pareto reports only)");
  cmd->add_option("--threads", o->threads, "Threads for the per-scenario metrics (default: cores)")
      ->check(CLI::Range(1, kMaxThreads));
  cmd->footer(
      "The page inlines plotly.js and d3 (pinned in tuner/cli/html/package-lock.json) and opens "
      "from disk with no network.");
  cmd->callback([o, status, traces]() {
    o->traces_given = traces->count() > 0;
    *status = Run(*o);
  });
}

}  // namespace ringtune
