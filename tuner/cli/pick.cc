#include "tuner/cli/pick.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "ringtune/config/json.h"
#include "ringtune/eval/batch.h"
#include "ringtune/objectives/metrics.h"
#include "tuner/cli/commands.h"

namespace ringtune {

std::string ReportPoint::Label() const {
  if (index < 0) return "the baseline";
  return fmt::format("pareto[{}] (evaluation {}{})", index, id, knee ? ", the knee" : "");
}

std::string GainsListText(const Gains& g) {
  std::string t;
  for (int i = 0; i < kNumGains; ++i) {
    const double v = GainAt(g, i);
    t += fmt::format("{}{}={}", i == 0 ? "" : ",", GainName(i),
                     std::isinf(v) ? std::string("null") : fmt::format("{}", v));
  }
  return t;
}

namespace {

[[noreturn]] void Bad(const PointReport& r, const std::string& what) {
  throw UsageError("report '" + r.path + "'" +
                   (r.family.empty() ? std::string() : ", family " + r.family) + ": " + what);
}

const nlohmann::json& Field(const PointReport& r, const nlohmann::json& obj,
                            const std::string& path, const std::string& key) {
  if (!obj.is_object() || !obj.contains(key)) Bad(r, path + key + ": missing");
  return obj.at(key);
}

/// The largest evaluation id a report can hold: ids count evaluations, and --budget is at
/// most 1e9.
constexpr long long kMaxEvaluationId = 999999999;

/// An integer field within [lo, hi], or UsageError naming its path, its value and the rule.
long IntegerField(const PointReport& r, const nlohmann::json& obj, const std::string& path,
                  const std::string& key, long long lo, long long hi, const std::string& rule) {
  const nlohmann::json& v = Field(r, obj, path, key);
  bool in_range = false;
  if (v.is_number_unsigned()) {  // nlohmann's type for every integer >= 0
    const unsigned long long u = v.get<unsigned long long>();
    in_range = hi >= 0 && u <= static_cast<unsigned long long>(hi) && static_cast<long long>(u) >= lo;
  } else if (v.is_number_integer()) {
    in_range = v.get<long long>() >= lo && v.get<long long>() <= hi;
  }
  if (!in_range) {
    Bad(r, path + key + ": " + Clip(v.dump()) + " must be " + rule);
  }
  return static_cast<long>(v.get<long long>());
}

/// An optional boolean: absent gives `fallback`, another type is refused.
bool BoolField(const PointReport& r, const nlohmann::json& obj, const std::string& path,
               const std::string& key, bool fallback) {
  if (!obj.contains(key)) return fallback;
  const nlohmann::json& v = obj.at(key);
  if (!v.is_boolean()) Bad(r, path + key + ": " + Clip(v.dump()) + " must be true or false");
  return v.get<bool>();
}

ReportPoint ReadPoint(const PointReport& r, const nlohmann::json& j, const std::string& path,
                      bool counted) {
  ReportPoint p;
  if (!j.is_object()) Bad(r, path.substr(0, path.size() - 1) + ": " + Clip(j.dump()) +
                             " must be an object (a point)");
  const nlohmann::json& gains = Field(r, j, path, "gains");
  // Every gain is written for every point: a missing one would silently take the built-in
  // default, which is not the gain the report's objectives were measured with.
  if (!gains.is_object()) Bad(r, path + "gains: " + Clip(gains.dump()) + " must be an object");
  for (int i = 0; i < kNumGains; ++i) {
    if (!gains.contains(GainName(i))) {
      Bad(r, path + "gains." + GainName(i) + ": missing (a report's point names every gain)");
    }
  }
  try {
    p.gains = GainsFromJson(gains, Gains{}, path + "gains");
  } catch (const ConfigError& e) {
    Bad(r, e.what());
  }
  const nlohmann::json& obj = Field(r, j, path, "objectives");
  for (const std::string& n : r.objectives) {
    const nlohmann::json& v = Field(r, obj, path + "objectives.", n);
    // Objectives are aggregated metrics: finite (the JSON reader refuses anything else) and
    // never negative.
    if (!v.is_number() || v.get<double>() < 0.0) {
      Bad(r, path + "objectives." + n + ": " + Clip(v.dump()) + " must be a number >= 0");
    }
    p.objectives.push_back(v.get<double>());
  }
  p.settled = IntegerField(r, j, path, "settled", 0, r.scenarios,
                           fmt::format("a count of settled scenarios (an integer from 0 to the "
                                       "report's {} scenarios)", r.scenarios));
  p.feasible = BoolField(r, j, path, "feasible", true);
  if (counted) {
    p.id = IntegerField(r, j, path, "id", 0, kMaxEvaluationId,
                        fmt::format("an evaluation id (an integer from 0 to {})", kMaxEvaluationId));
    p.dominates_baseline = BoolField(r, j, path, "dominates_baseline", false);
    if (j.contains("flags")) {
      const nlohmann::json& flags = j.at("flags");
      if (!flags.is_array()) Bad(r, path + "flags: " + Clip(flags.dump()) + " must be an array of names");
      for (size_t i = 0; i < flags.size(); ++i) {
        if (!flags[i].is_string()) {
          Bad(r, fmt::format("{}flags[{}]: {} must be a name", path, i, Clip(flags[i].dump())));
        }
        p.flags.push_back(flags[i].get<std::string>());
      }
    }
  }
  return p;
}

std::string IdList(const PointReport& r) {
  std::string ids;
  const size_t n = std::min<size_t>(r.front.size(), 20);
  for (size_t i = 0; i < n; ++i) ids += (i == 0 ? "" : ", ") + std::to_string(r.front[i].id);
  if (r.front.size() > n) ids += ", ...";
  return ids;
}

std::string ValidNames(const PointReport& r) {
  std::string s;
  for (const std::string& n : r.objectives) s += n + ", ";
  for (int g = 0; g < kNumGains; ++g) s += std::string(GainName(g)) + ", ";
  return s + "settled, settled_fraction, feasible, dominates_baseline, id";
}

/// The value of NAME for a point; UsageError (naming `option`) for a name the report lacks.
double ValueOf(const PointReport& r, const ReportPoint& p, const std::string& name,
               const std::string& option) {
  for (size_t i = 0; i < r.objectives.size(); ++i) {
    if (r.objectives[i] == name) return p.objectives[i];
  }
  for (int g = 0; g < kNumGains; ++g) {
    if (name == GainName(g)) return GainAt(p.gains, g);
  }
  if (name == "settled") return static_cast<double>(p.settled);
  if (name == "settled_fraction") {
    return r.scenarios > 0 ? static_cast<double>(p.settled) / static_cast<double>(r.scenarios) : 0.0;
  }
  if (name == "feasible") return p.feasible ? 1.0 : 0.0;
  if (name == "dominates_baseline") return p.dominates_baseline ? 1.0 : 0.0;
  if (name == "id") return static_cast<double>(p.id);
  if (MetricIndex(name) >= 0) {
    throw UsageError(option + ": '" + Clip(name) + "' is a metric but not an objective of this "
                     "report, which holds only its objectives per point (" + ValidNames(r) +
                     "); `ringtune evaluate --from-report` gives every metric of one point");
  }
  throw UsageError(option + ": unknown name '" + Clip(name) + "'; valid names: " + ValidNames(r));
}

struct Comparison {
  std::string name, op;
  double value = 0.0;
  std::string text;
};

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

std::vector<Comparison> ParseWhere(const PointReport& r, const std::string& where) {
  std::vector<Comparison> out;
  size_t start = 0;
  while (true) {
    const size_t comma = where.find(',', start);
    const std::string clause =
        Trim(where.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    const size_t at = clause.find_first_of("<>=!");
    if (clause.empty() || at == std::string::npos || at == 0) {
      throw UsageError("--where: '" + Clip(clause) + "' must be NAME OP VALUE with OP one of <, "
                       "<=, >, >=, ==, != (e.g. 'overshoot<0.5,settled==all')");
    }
    Comparison c;
    c.text = clause;
    c.name = Trim(clause.substr(0, at));
    size_t len = 1;
    if (at + 1 < clause.size() && clause[at + 1] == '=') len = 2;
    c.op = clause.substr(at, len);
    if (c.op == "=" || c.op == "!") {
      throw UsageError("--where: '" + Clip(clause) + "': '" + c.op + "' is not an operator (use "
                       "==, !=, <, <=, > or >=)");
    }
    const std::string value = Trim(clause.substr(at + len));
    // The name must exist (ValueOf throws otherwise), on the baseline as on any point.
    ValueOf(r, r.baseline, c.name, "--where");
    if (value == "all" && c.name == "settled") {
      c.value = static_cast<double>(r.scenarios);
    } else if (value == "true" || value == "false") {
      c.value = value == "true" ? 1.0 : 0.0;
    } else {
      char* end = nullptr;
      errno = 0;
      c.value = std::strtod(value.c_str(), &end);
      if (value.empty() || end != value.c_str() + value.size() || errno == ERANGE ||
          std::isnan(c.value)) {
        throw UsageError("--where: '" + Clip(clause) + "': '" + Clip(value) + "' is not a number" +
                         (c.name == "settled" ? " (or all)" : ""));
      }
    }
    out.push_back(c);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

bool Holds(double x, const std::string& op, double v) {
  if (op == "<") return x < v;
  if (op == "<=") return x <= v;
  if (op == ">") return x > v;
  if (op == ">=") return x >= v;
  if (op == "==") return x == v;
  return x != v;  // "!="
}

}  // namespace

PointReport ReadPointReport(const std::string& path, const std::string& family) {
  std::string text;
  try {
    text = ReadInputFile(path, "report '" + path + "': cannot read it: ");
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
  return ParsePointReport(text, path, family);
}

namespace {

/// Family `family` of compare report `doc`, as the Pareto report a tune of that family writes:
/// its config (the compare's with the family's search_space and reference), the report's
/// objectives and scenarios, and the family's baseline, front, knee and hypervolume.
nlohmann::json FamilyReport(PointReport* r, const nlohmann::json& doc, const std::string& family) {
  if (!doc.contains("families") || !doc.at("families").is_array()) {
    Bad(*r, "a compare report whose families is missing or not an array");
  }
  const nlohmann::json& families = doc.at("families");
  std::string names;
  const nlohmann::json* f = nullptr;
  for (size_t k = 0; k < families.size(); ++k) {
    const nlohmann::json& name = Field(*r, families[k], fmt::format("families[{}].", k), "name");
    if (!name.is_string()) Bad(*r, fmt::format("families[{}].name: not a name", k));
    names += (names.empty() ? "" : ", ") + name.get<std::string>();
    if (name.get<std::string>() == family) f = &families[k];
  }
  names = Clip(names, 160);  // a refusal stays one readable line whatever the report holds
  if (family.empty()) {
    Bad(*r, "a compare report (families " + (names.empty() ? std::string("none") : names) +
                "); choose one with --family NAME");
  }
  if (f == nullptr) {
    Bad(*r, "--family " + Clip(family) + ": not a family of this compare report (" +
                (names.empty() ? std::string("it has none") : names) + ")");
  }
  r->family = family;
  nlohmann::json config = Field(*r, doc, "", "config");
  if (!config.is_object()) {
    Bad(*r, "config: " + Clip(config.dump()) + " must be an object (the run's resolved config)");
  }
  config["tuner"] = Field(*r, *f, "", "search_space");
  const bool feedforward =
      family.size() > 3 && family.compare(family.size() - 3, 3, "_ff") == 0;
  if (feedforward) {
    config["reference"] = {{"feedforward", true}};
  } else {
    config.erase("reference");
  }
  // "scenarios" is the batch size; a report without it has it in its config.
  nlohmann::json scenarios;
  if (doc.contains("scenarios")) {
    scenarios = doc.at("scenarios");
  } else {
    try {
      scenarios = Batch(ParseConfig(config.dump(), "report '" + r->path + "' config")).size();
    } catch (const ConfigError& e) {
      Bad(*r, std::string("scenarios: missing, and the config does not load: ") + e.what());
    }
  }
  nlohmann::json out = {{"schema", "ringtune.pareto/1"},
                        {"config", config},
                        {"objectives", Field(*r, doc, "", "objectives")},
                        {"scenarios", scenarios},
                        {"baseline", Field(*r, *f, "", "baseline")},
                        {"pareto", Field(*r, *f, "", "pareto")},
                        {"knee", Field(*r, *f, "", "knee")}};
  if (f->contains("hypervolume")) out["hypervolume"] = f->at("hypervolume");
  return out;
}

}  // namespace

PointReport ParsePointReport(const std::string& text, const std::string& path,
                             const std::string& family) {
  PointReport r;
  r.path = path;
  nlohmann::json doc;
  try {
    doc = ParseJsonText(text, "report '" + path + "'");
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
  if (!doc.is_object()) Bad(r, "not a JSON object");
  const nlohmann::json& schema_field = doc.contains("schema") ? doc.at("schema") : nlohmann::json();
  std::string schema = schema_field.is_string() ? schema_field.get<std::string>() : "";
  if (schema == "ringtune.compare/1") {
    doc = FamilyReport(&r, doc, family);
    schema = "ringtune.pareto/1";
  } else if (!family.empty() && schema == "ringtune.pareto/1") {
    Bad(r, "--family " + Clip(family) + ": this is a Pareto report (of `ringtune tune` or "
           "`ringtune sanity --out`), not a compare report; --family selects a family of the "
           "report of `ringtune compare` (drop --family)");
  }
  if (schema != "ringtune.pareto/1") {
    Bad(r, "schema is '" + Clip(schema) + "', not ringtune.pareto/1 (the report of `ringtune "
           "tune` or `ringtune sanity --out`)");
  }
  r.config = Field(r, doc, "", "config");
  // The resolved config the run used, always written as an object: anything else would make
  // --from-report run the built-in defaults instead.
  if (!r.config.is_object()) {
    Bad(r, "config: " + Clip(r.config.dump()) + " must be an object (the run's resolved config)");
  }
  const nlohmann::json& names = Field(r, doc, "", "objectives");
  if (!names.is_array()) Bad(r, "objectives: not an array");
  for (const auto& n : names) {
    if (!n.is_string()) Bad(r, "objectives: not an array of names");
    if (TunerMetricIndex(n.get<std::string>()) < 0) {
      Bad(r, "objectives: " + Clip(n.dump()) + " is not a tuner objective (a metric name or "
             "settled_fraction)");
    }
    r.objectives.push_back(n.get<std::string>());
  }
  r.scenarios = IntegerField(r, doc, "", "scenarios", 1, kMaxScenarios,
                             fmt::format("a scenario count (an integer from 1 to {})",
                                         kMaxScenarios));
  r.baseline = ReadPoint(r, Field(r, doc, "", "baseline"), "baseline.", false);
  const nlohmann::json& front = Field(r, doc, "", "pareto");
  if (!front.is_array()) Bad(r, "pareto: not an array");
  for (size_t i = 0; i < front.size(); ++i) {
    ReportPoint p = ReadPoint(r, front[i], fmt::format("pareto[{}].", i), true);
    p.index = static_cast<long>(i);
    r.front.push_back(p);
  }
  const nlohmann::json& knee = Field(r, doc, "", "knee");
  if (!knee.is_null()) {
    if (r.front.empty()) Bad(r, "knee: " + Clip(knee.dump()) + " must be null (pareto is empty)");
    r.knee = IntegerField(r, knee, "knee.", "index", 0, static_cast<long long>(r.front.size()) - 1,
                          "an index into pareto");
    r.front[static_cast<size_t>(r.knee)].knee = true;
    // The rule and the scales only explain the knee (pick's note on stderr): read when they
    // are of their type, otherwise left out of the note.
    if (knee.contains("rule") && knee.at("rule").is_string()) {
      r.knee_rule = knee.at("rule").get<std::string>();
    }
  }
  if (doc.contains("hypervolume") && doc.at("hypervolume").is_object()) {
    const nlohmann::json& hv = doc.at("hypervolume");
    const nlohmann::json* scales = nullptr;
    if (hv.contains("normalization") && hv.at("normalization").is_object() &&
        hv.at("normalization").contains("scales")) {
      scales = &hv.at("normalization").at("scales");
    }
    if (scales != nullptr && scales->is_object()) {
      std::vector<double> s;
      for (const std::string& n : r.objectives) {
        if (!scales->contains(n) || !scales->at(n).is_number() ||
            !(scales->at(n).get<double>() > 0.0)) {
          s.clear();
          break;
        }
        s.push_back(scales->at(n).get<double>());
      }
      if (s.size() == r.objectives.size()) r.scales = s;
    }
  }
  return r;
}

void AddPointSelectorOptions(CLI::App* cmd, PointSelector* s) {
  cmd->add_option("--point", s->point,
                  "The point: knee (default), baseline, or an evaluation id (the table's id "
                  "column)");
  cmd->add_option("--where", s->where,
                  "Comparisons that must all hold, e.g. 'overshoot<0.5,settled==all' (on "
                  "objectives, gains, settled, settled_fraction, feasible, dominates_baseline)");
  cmd->add_option("--minimise,--minimize", s->minimise,
                  "Of the matching points, the one with the smallest value of this objective or "
                  "gain");
  cmd->add_option("--family", s->family,
                  "With a compare report: the family whose front the points come from "
                  "(gradient, damped, damped_ff, gradient_ff)");
}

std::vector<const ReportPoint*> SelectPoints(const PointReport& r, const PointSelector& s) {
  if (!s.point.empty() && (!s.where.empty() || !s.minimise.empty())) {
    throw UsageError("--point names one point; it excludes --where and --minimise");
  }
  if (!s.point.empty() || !s.given()) {
    const std::string p = s.point.empty() ? "knee" : s.point;
    if (p == "baseline") return {&r.baseline};
    if (p == "knee") {
      if (r.knee < 0) {
        throw UsageError("--point knee: report '" + r.path + "' has no knee (no feasible front "
                         "point); use --point baseline or --point ID");
      }
      return {&r.front[static_cast<size_t>(r.knee)]};
    }
    char* end = nullptr;
    errno = 0;
    const long id = std::strtol(p.c_str(), &end, 10);
    if (end != p.c_str() + p.size() || errno == ERANGE || id < 0) {
      throw UsageError("--point: '" + Clip(p) + "' is not knee, baseline or an evaluation id");
    }
    for (const ReportPoint& q : r.front) {
      if (q.id == id) return {&q};
    }
    throw UsageError(fmt::format("--point {}: no front point has evaluation id {}; the front "
                                 "has {} points, ids {}",
                                 id, id, r.front.size(), IdList(r)));
  }
  std::vector<const ReportPoint*> matches;
  const std::vector<Comparison> where =
      s.where.empty() ? std::vector<Comparison>{} : ParseWhere(r, s.where);
  for (const ReportPoint& q : r.front) {
    bool ok = true;
    for (const Comparison& c : where) ok = ok && Holds(ValueOf(r, q, c.name, "--where"), c.op, c.value);
    if (ok) matches.push_back(&q);
  }
  if (matches.empty()) {
    throw UsageError(fmt::format("--where '{}': none of the {} front points matches", Clip(s.where),
                                 r.front.size()));
  }
  if (!s.minimise.empty()) {
    ValueOf(r, r.baseline, s.minimise, "--minimise");  // the name is checked even for one match
    const ReportPoint* best = matches.front();
    for (const ReportPoint* q : matches) {
      if (ValueOf(r, *q, s.minimise, "--minimise") < ValueOf(r, *best, s.minimise, "--minimise")) {
        best = q;
      }
    }
    return {best};
  }
  return matches;
}

const ReportPoint& SelectOnePoint(const PointReport& r, const PointSelector& s, bool all_hint) {
  const std::vector<const ReportPoint*> m = SelectPoints(r, s);
  if (m.size() == 1) return *m.front();
  std::string ids;
  for (size_t i = 0; i < m.size() && i < 20; ++i) ids += (i == 0 ? "" : ", ") + std::to_string(m[i]->id);
  if (m.size() > 20) ids += ", ...";
  throw UsageError(fmt::format("--where '{}': {} front points match (ids {}); choose one with "
                               "--minimise NAME or --point ID{}",
                               Clip(s.where), m.size(), ids, all_hint ? ", or list them with --all" : ""));
}

Config ConfigFromReport(const PointReport& r, const std::vector<std::string>& sets,
                        const Gains* gains) {
  nlohmann::json doc = r.config;
  if (gains != nullptr) doc["gains"] = GainsJson(*gains);
  return ParseConfig(doc.dump(), "report '" + r.path + "' config", sets);
}

Config CommandConfig(const char* command, const std::string& config,
                     const std::string& from_report, const std::vector<std::string>& sets,
                     const PointSelector& selector, bool select,
                     std::vector<std::string>* inputs, ChosenPoint* chosen) {
  if (from_report.empty()) {
    if (!selector.family.empty()) {
      throw UsageError("--family " + Clip(selector.family) + " selects a family of a compare "
                       "report: it needs --from-report REPORT");
    }
    *inputs = InputsOf(config);
    return LoadConfig(config, sets);
  }
  *inputs = {from_report};
  const PointReport report = ReadPointReport(from_report, selector.family);
  if (!select) return ConfigFromReport(report, sets, nullptr);
  const ReportPoint& p = SelectOnePoint(report, selector);
  std::fprintf(stderr, "%s: %s of %s%s\n", command, p.Label().c_str(), from_report.c_str(),
               report.family.empty() ? "" : (", family " + report.family).c_str());
  if (chosen != nullptr) {
    chosen->given = true;
    chosen->label = p.Label();
    chosen->objectives = report.objectives;
    chosen->values = p.objectives;
  }
  return ConfigFromReport(report, sets, &p.gains);
}

}  // namespace ringtune
