#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "ringtune/config/version.h"
#include "ringtune/objectives/metrics.h"
#include "ringtune/report/checks.h"

namespace ringtune {

namespace {

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

nlohmann::json PointJson(const CheckedPoint& from, const Gains& gains) {
  return {{"label", from.label},
          {"id", from.id < 0 ? nlohmann::json(nullptr) : nlohmann::json(from.id)},
          {"gains", GainsJson(gains)}};
}

/// The keys a sensitivity and a verify report open with: schema, tool, the report read and the
/// point checked.
nlohmann::json CheckReportHead(const char* schema, const CheckedPoint& from, const Gains& gains) {
  nlohmann::json out;
  out["schema"] = schema;
  out["tool"] = ToolJson();
  out["report"] = from.report;
  out["point"] = PointJson(from, gains);
  return out;
}

nlohmann::json ByObjective(const std::vector<std::string>& names, const std::vector<double>& v) {
  nlohmann::json out = nlohmann::json::object();
  for (size_t i = 0; i < names.size(); ++i) out[names[i]] = Number(v[i]);
  return out;
}

nlohmann::json SampleJson(const SensitivityResult& r, const SensitivitySample& s) {
  return {{"step", s.step},
          {"gain", s.gain},
          {"outside_bounds", s.outside_bounds},
          {"objectives", ByObjective(r.objectives, s.objectives)},
          {"elasticity", ByObjective(r.objectives, s.elasticity)},
          {"settled", s.settled},
          {"settled_elasticity", Number(s.settled_elasticity)}};
}

nlohmann::json MarginJson(const SensitivityMargin& m) {
  return {{"broken", m.broken},
          {"change", m.broken ? nlohmann::json(m.change) : nlohmann::json(nullptr)},
          {"gain", m.broken ? nlohmann::json(m.gain) : nlohmann::json(nullptr)},
          {"safe", m.safe},
          {"limit", m.limit},
          {"what", m.broken ? nlohmann::json(m.what) : nlohmann::json(nullptr)}};
}

/// Rows of cells, left-aligned first column, the rest right-aligned, two spaces apart.
std::string Table(const std::vector<std::vector<std::string>>& rows, const std::string& indent) {
  std::vector<size_t> w;
  for (const auto& row : rows) {
    if (w.size() < row.size()) w.resize(row.size(), 0);
    for (size_t c = 0; c < row.size(); ++c) w[c] = std::max(w[c], row[c].size());
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line = indent;
    for (size_t c = 0; c < row.size(); ++c) {
      if (c > 0) line += "  ";
      line += c == 0 ? fmt::format("{:<{}}", row[c], w[c]) : fmt::format("{:>{}}", row[c], w[c]);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

std::string Elasticity(double e) {
  if (!std::isfinite(e)) return "n/a";
  return e == 0.0 ? "0" : fmt::format("{:+.3g}", e);  // no "-0"
}

std::string Percent(double change) { return fmt::format("{:.3g} %", 100.0 * change); }

std::string MarginCell(const SensitivityMargin& m, int side) {
  if (m.broken) return fmt::format("{}{:.3g}%", side < 0 ? "-" : "+", 100.0 * m.change);
  if (m.limit == 0.0) return "bound";
  return "none";
}

std::string UnitOf(const std::string& name) {
  const char* u = MetricUnit(name);
  return u == nullptr ? "" : fmt::format(" [{}]", u);
}

}  // namespace

nlohmann::json SensitivityReportJson(const SensitivityResult& r, const CheckedPoint& from) {
  nlohmann::json out = CheckReportHead("ringtune.sensitivity/1", from, r.point);
  out["objectives"] = r.objectives;
  out["scenarios"] = r.scenarios;
  out["settled"] = r.settled;
  out["feasible"] = r.feasible;
  out["values"] = ByObjective(r.objectives, r.values);
  out["steps"] = r.steps;
  out["margin_tolerance"] = r.margin_tolerance;
  out["evaluations"] = r.evaluations;
  out["sharpest"] = r.sharpest < 0 ? nlohmann::json(nullptr)
                                   : nlohmann::json(GainName(r.gains[r.sharpest].gain));
  nlohmann::json gains = nlohmann::json::array();
  for (const GainSensitivity& g : r.gains) {
    nlohmann::json down = nlohmann::json::array(), up = nlohmann::json::array();
    for (const SensitivitySample& s : g.down) down.push_back(SampleJson(r, s));
    for (const SensitivitySample& s : g.up) up.push_back(SampleJson(r, s));
    gains.push_back({{"name", GainName(g.gain)},
                     {"value", g.value},
                     {"bounds", {{"min", g.min}, {"max", g.max}, {"log", g.log}}},
                     {"sharpness", g.sharpness},
                     {"sharpest_objective", g.sharpest_objective.empty()
                                                ? nlohmann::json(nullptr)
                                                : nlohmann::json(g.sharpest_objective)},
                     {"down", down},
                     {"up", up},
                     {"margin", {{"down", MarginJson(g.margin_down)},
                                 {"up", MarginJson(g.margin_up)}}}});
  }
  out["gains"] = gains;
  return out;
}

std::string SensitivityText(const SensitivityResult& r, const CheckedPoint& from) {
  std::string t = fmt::format(
      "sensitivity of {} of {}: {} scenarios, {} settled{}; {} evaluations\n", from.label,
      from.report, r.scenarios, r.settled, r.feasible ? "" : ", infeasible", r.evaluations);
  t += "  elasticity: relative change of an objective per relative change of the gain, with the "
       "gain lowered / raised by the step\n"
       "  settled: scenarios settled there; margin: the smallest change found that breaks the "
       "point (none: not within the bounds)\n";
  // Rows sharpest first (a stable order: ties keep GainName() order).
  std::vector<size_t> order(r.gains.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return r.gains[a].sharpness > r.gains[b].sharpness;
  });
  for (size_t k = 0; k < r.steps.size(); ++k) {
    const double step = r.steps[k];
    t += fmt::format("\n  step {}:\n", Percent(step));
    std::vector<std::vector<std::string>> rows;
    std::vector<std::string> head = {"gain", "value"};
    for (const std::string& n : r.objectives) head.push_back(n + " -/+");
    head.push_back(fmt::format("settled -/+{}", Percent(step)));
    head.push_back("margin -/+");
    head.push_back("");
    rows.push_back(head);
    for (size_t gi : order) {
      const GainSensitivity& g = r.gains[gi];
      std::vector<std::string> row = {GainName(g.gain), fmt::format("{:.6g}", g.value)};
      if (g.down.empty()) {
        for (size_t j = 0; j < r.objectives.size() + 2; ++j) row.push_back("-");
        row.push_back(g.value == 0.0 ? "(at 0: no relative step)" : "(no cap: no relative step)");
        rows.push_back(row);
        continue;
      }
      const SensitivitySample& d = g.down[k];
      const SensitivitySample& u = g.up[k];
      for (size_t j = 0; j < r.objectives.size(); ++j) {
        row.push_back(Elasticity(d.elasticity[j]) + " " + Elasticity(u.elasticity[j]));
      }
      row.push_back(fmt::format("{}{} {}{}", d.settled, d.outside_bounds ? "*" : "", u.settled,
                                u.outside_bounds ? "*" : ""));
      row.push_back(MarginCell(g.margin_down, -1) + " " + MarginCell(g.margin_up, 1));
      row.push_back(static_cast<long>(gi) == r.sharpest ? "<- sharpest" : "");
      rows.push_back(row);
    }
    t += Table(rows, "  ");
  }
  bool outside = false;
  for (const GainSensitivity& g : r.gains) {
    for (const auto* side : {&g.down, &g.up}) {
      for (const SensitivitySample& s : *side) outside = outside || s.outside_bounds;
    }
  }
  if (outside) t += "  * the perturbed gain lies outside its tuner.bounds\n";
  t += fmt::format("\n  margins (the smallest relative change found to break the point, to {} "
                   "of itself; scanned up to the bounds):\n",
                   Percent(r.margin_tolerance));
  for (const GainSensitivity& g : r.gains) {
    if (g.down.empty()) continue;
    auto line = [&](const SensitivityMargin& m, int side) {
      const char* dir = side < 0 ? "down" : "up";
      if (m.broken) {
        return fmt::format("    {} {}: {}{} ({} = {:.6g}): {}\n", GainName(g.gain), dir,
                           side < 0 ? "-" : "+", Percent(m.change), GainName(g.gain), m.gain,
                           m.what);
      }
      if (m.limit == 0.0) {
        return fmt::format("    {} {}: at its bound {:.6g}\n", GainName(g.gain), dir,
                           side < 0 ? g.min : g.max);
      }
      return fmt::format("    {} {}: none within bounds (to {} = {:.6g}, {}{})\n",
                         GainName(g.gain), dir, GainName(g.gain), side < 0 ? g.min : g.max,
                         side < 0 ? "-" : "+", Percent(m.limit));
    };
    t += line(g.margin_down, -1);
    t += line(g.margin_up, 1);
  }
  if (r.sharpest >= 0) {
    const GainSensitivity& g = r.gains[static_cast<size_t>(r.sharpest)];
    t += fmt::format("\n  the point is sharpest in {}: {} changes by up to {:.3g} % per 1 % of "
                     "{}\n",
                     GainName(g.gain), g.sharpest_objective, g.sharpness, GainName(g.gain));
  } else {
    t += "\n  no objective changes with any gain at these steps\n";
  }
  return t;
}

nlohmann::json VerifyReportJson(const VerifyResult& r, const CheckedPoint& from) {
  nlohmann::json out = CheckReportHead("ringtune.verify/1", from, r.point);
  out["baseline"] = GainsJson(r.baseline);
  out["scenarios"] = r.scenarios;
  out["seed"] = r.seed;
  out["scenario_names"] = r.scenario_names;
  out["objectives"] = r.objectives;
  nlohmann::json cmp = nlohmann::json::object();
  for (size_t i = 0; i < r.objectives.size(); ++i) {
    cmp[r.objectives[i]] = {{"point", r.point_values[i]},
                            {"baseline", r.baseline_values[i]},
                            {"better", r.comparison[i] < 0},
                            {"worse", r.comparison[i] > 0}};
  }
  out["comparison"] = cmp;
  out["settled"] = {{"point", r.point_settled},
                    {"baseline", r.baseline_settled},
                    {"required", r.required_settled}};
  nlohmann::json constraints = nlohmann::json::array();
  for (const VerifyConstraint& c : r.constraints) {
    constraints.push_back({{"rule", c.rule}, {"value", c.value}, {"holds", c.holds}});
  }
  out["constraints"] = constraints;
  nlohmann::json worst = nlohmann::json::object();
  for (const WorstScenario& w : r.worst) {
    worst[w.objective] =
        w.scenario < 0 ? nlohmann::json(nullptr)
                       : nlohmann::json{{"scenario", w.scenario}, {"name", w.name},
                                        {"value", w.value}};
  }
  out["worst"] = worst;
  out["checks"] = {{"settles", r.settles},
                   {"dominates_baseline", r.dominates},
                   {"constraints", r.constraints_hold}};
  out["holds"] = r.holds;
  return out;
}

std::string VerifyText(const VerifyResult& r, const CheckedPoint& from) {
  std::string t = fmt::format(
      "verify {} of {} on {} fresh scenarios (seed {}) against the baseline:\n", from.label,
      from.report, r.scenarios, r.seed);
  std::vector<std::vector<std::string>> rows = {
      {"objective", "point", "baseline", "", "worst scenario (point)"}};
  for (size_t i = 0; i < r.objectives.size(); ++i) {
    const WorstScenario& w = r.worst[i];
    std::string worst = "-";
    if (w.scenario >= 0) {
      worst = r.objectives[i] == kSettledFractionName
                  ? fmt::format("{} (not settled)", w.name)
                  : fmt::format("{} ({:.6g})", w.name, w.value);
    }
    rows.push_back({r.objectives[i] + UnitOf(r.objectives[i]),
                    fmt::format("{:.6g}", r.point_values[i]),
                    fmt::format("{:.6g}", r.baseline_values[i]),
                    r.comparison[i] < 0 ? "better" : (r.comparison[i] > 0 ? "WORSE" : "equal"),
                    worst});
  }
  rows.push_back({"settled", fmt::format("{}/{}", r.point_settled, r.scenarios),
                  fmt::format("{}/{}", r.baseline_settled, r.scenarios), "", ""});
  t += Table(rows, "  ");
  t += fmt::format("  settles: {} ({} of {} settle, at least {} needed: the share it settled in "
                   "its report)\n",
                   r.settles ? "yes" : "NO", r.point_settled, r.scenarios, r.required_settled);
  t += fmt::format("  dominates the baseline: {}\n", r.dominates ? "yes" : "NO");
  if (r.constraints.empty()) {
    t += "  constraints: none configured\n";
  } else {
    for (const VerifyConstraint& c : r.constraints) {
      t += fmt::format("  constraint {}: {} ({:.6g})\n", c.rule, c.holds ? "holds" : "CROSSED",
                       c.value);
    }
  }
  t += fmt::format("verify: {}\n", r.holds ? "the point holds on the fresh batch"
                                           : "the point does NOT hold on the fresh batch");
  return t;
}

}  // namespace ringtune
