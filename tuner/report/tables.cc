// The text tables the CLI prints: points, the front, the compare table and an evaluation's
// aggregated metrics.
#include "ringtune/report/report.h"

#include <fmt/format.h>

#include "ringtune/config/json.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace ringtune {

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

namespace {

/// A row's flags as the compact table writes them: "dominates-baseline" as "dom", and the
/// baseline row's "baseline gains" as "baseline".
std::string CompactFlags(const std::string& flags) {
  if (flags == "baseline gains") return "baseline";
  std::string out;
  size_t at = 0;
  while (at < flags.size()) {
    size_t end = flags.find(' ', at);
    if (end == std::string::npos) end = flags.size();
    const std::string word = flags.substr(at, end - at);
    at = end + 1;
    if (word.empty()) continue;
    out += (out.empty() ? "" : " ") + (word == "dominates-baseline" ? std::string("dom") : word);
  }
  return out;
}

}  // namespace

std::string PointsTable(const std::vector<std::string>& names, const std::vector<PointRow>& rows,
                        int digits) {
  const bool compact = digits == kCompact;
  if (compact) digits = 6;
  std::vector<std::vector<std::string>> cells;
  std::vector<std::string> header = {"", "id"};
  for (int g = 0; g < kNumGains; ++g) header.push_back(GainName(g));
  for (const std::string& n : names) header.push_back(compact ? n : ObjectiveHeader(n));
  header.push_back("settled");
  cells.push_back(header);
  std::vector<std::string> units;  // the compact table's second header line
  if (compact) {
    units.assign(header.size(), "");
    for (size_t i = 0; i < names.size(); ++i) {
      const char* unit = MetricUnit(names[i]);
      units[2 + kNumGains + i] = std::string("[") + (unit != nullptr ? unit : "-") + "]";
    }
    cells.push_back(units);
  }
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
    const size_t heading = compact ? 2 : 1;  // header lines
    const std::string flags = k == 0           ? "flags"
                              : k < heading    ? ""
                              : compact        ? CompactFlags(rows[k - heading].flags)
                                               : rows[k - heading].flags;
    line += "  " + flags;
    while (!line.empty() && line.back() == ' ') line.pop_back();
    t += line + "\n";
  }
  return t;
}

std::string FrontTable(const TuneSummary& s, int digits) {
  const std::vector<std::string>& names = s.config.tuner.objectives;
  auto row = [&](const std::string& label, const ScoredEvaluation& e, bool counted,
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
  if (digits == kCompact) {
    t += "(gains and objectives to 6 significant digits, every digit in the report; dom: "
         "dominates the baseline on every objective)\n";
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
  std::string t = fmt::format("{} ({} scenarios):", Printable(s.config.name), s.scenarios);
  for (size_t k = 0; k < n; ++k) t += (k ? " vs " : " ") + FamilyLabel(s.families[k]);
  t += "\n";
  auto num = [](double v) { return std::isnan(v) ? std::string("-") : fmt::format("{:.5g}", v); };
  auto header = [&](const std::string& title) {
    std::string h = fmt::format("  -- {} --\n  {:<32}", title, "objective [unit]");
    for (const FamilySummary& f : s.families) h += fmt::format(" {:>22}", f.name);
    return h + fmt::format("   {}\n", "verdict");
  };
  auto settled_row = [&](const std::function<std::string(const FamilySummary&)>& cell) {
    std::string r = fmt::format("  {:<32}", "settled [scenarios]");
    for (const FamilySummary& f : s.families) r += fmt::format(" {:>22}", cell(f));
    return r + "\n";
  };
  // Per family, the objectives it wins ("settling_time, overshoot") and how many.
  auto won = [&](const std::vector<int>& v, size_t family, long* count) {
    std::string w;
    *count = 0;
    for (size_t i = 0; i < v.size(); ++i) {
      if (v[i] != static_cast<int>(family)) continue;
      w += (w.empty() ? "" : ", ") + names[i];
      ++*count;
    }
    return w;
  };
  auto split = [&](const std::vector<int>& v) {
    std::string text;
    long ties = 0;
    for (int w : v) ties += w == kVerdictTie ? 1 : 0;
    for (size_t k = 0; k < n; ++k) {
      long c = 0;
      const std::string w = won(v, k, &c);
      if (c == 0) continue;
      text += fmt::format("{}{} on {} of {} ({})", text.empty() ? "" : "; ", s.families[k].name, c,
                          v.size(), w);
    }
    if (ties > 0) text += fmt::format("{}{} tied", text.empty() ? "" : "; ", ties);
    return text.empty() ? std::string("no family has a value") : text;
  };
  // 1. The configured gains: one gains vector per family, so each column is one design.
  t += header("configured gains");
  for (size_t i = 0; i < names.size(); ++i) {
    t += fmt::format("  {:<32}", ObjectiveHeader(names[i]));
    for (const FamilySummary& f : s.families)
      t += fmt::format(" {:>22}", num(ReportedObjective(names[i], f.configured.objectives[i])));
    t += fmt::format("   {}\n", s.VerdictText(s.configured_verdict[i]));
  }
  t += settled_row([&](const FamilySummary& f) {
    return fmt::format("{}/{}", f.configured.settled, s.scenarios);
  });
  // 2. The knees: one front point per family (the point `pick --family NAME` gives), so each
  // column is one design.
  std::string ids;
  for (const FamilySummary& f : s.families) {
    ids += (ids.empty() ? "" : ", ") + f.name + " " +
           (f.tuned.has_knee() ? fmt::format("id {}", f.tuned.front[f.tuned.knee].record.id)
                               : std::string("none"));
  }
  t += header("tuned knees, one front point per family: " + ids);
  for (size_t i = 0; i < names.size(); ++i) {
    t += fmt::format("  {:<32}", ObjectiveHeader(names[i]));
    for (const FamilySummary& f : s.families) {
      const double v = f.tuned.has_knee() ? f.tuned.front[f.tuned.knee].record.objectives[i]
                                          : std::nan("");
      t += fmt::format(" {:>22}", num(std::isnan(v) ? v : ReportedObjective(names[i], v)));
    }
    t += fmt::format("   {}\n", s.VerdictText(s.knee_verdict[i]));
  }
  t += settled_row([&](const FamilySummary& f) {
    return f.tuned.has_knee()
               ? fmt::format("{}/{}", f.tuned.front[f.tuned.knee].record.settled, s.scenarios)
               : std::string("-");
  });
  // 3. The tuned fronts: per objective, the family's best front value and the evaluation id
  // of the point it comes from. A column joins several points, not one design.
  t += header("best on each tuned front, from different front points: (id N) = the point of "
              "that value");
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
  t += fmt::format("  {:<32}", "hypervolume [-], one normalisation");
  for (const FamilySummary& f : s.families) t += fmt::format(" {:>22.5g}", f.tuned.hypervolume);
  t += fmt::format("   {}\n", s.VerdictText(s.hypervolume_verdict));
  // 4. The verdicts, each of its own measure: the fronts as a whole (the hypervolume), the
  // knees, and the best values.
  std::string others;
  for (size_t k = 0; k < n; ++k) {
    if (static_cast<int>(k) == s.hypervolume_verdict) continue;
    others += fmt::format("{}{} {:.4g}", others.empty() ? "" : ", ", s.families[k].name,
                          s.families[k].tuned.hypervolume);
  }
  t += "verdict, hypervolume of the fronts (one normalisation): ";
  if (s.hypervolume_verdict >= 0) {
    const FamilySummary& w = s.families[s.hypervolume_verdict];
    t += fmt::format("{} is largest, {:.4g}, against {}\n", w.name, w.tuned.hypervolume, others);
  } else {
    t += fmt::format("no single family: the largest tie ({})\n", others);
  }
  t += "verdict, knees (one point per family): " + split(s.knee_verdict) + "\n";
  t += "verdict, best values (from different front points): " + split(s.tuned_verdict) + "\n";
  std::string knees;
  for (size_t k = 0; k < n; ++k) {
    long c = 0;
    won(s.knee_verdict, k, &c);
    knees += fmt::format("{}{} {}", knees.empty() ? "" : ", ", s.families[k].name, c);
  }
  if (s.hypervolume_verdict >= 0) {
    t += fmt::format("overall: {} has the largest front hypervolume; objectives won by the knees: "
                     "{} (of {})\n",
                     s.families[s.hypervolume_verdict].name, knees, names.size());
  } else {
    t += fmt::format("overall: no single family: the largest hypervolumes tie; objectives won by "
                     "the knees: {} (of {})\n",
                     knees, names.size());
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

std::string WorstScenarioTable(const Evaluation& e, const std::vector<std::string>& names) {
  if (e.per_scenario.empty()) return "";
  std::string t = fmt::format("worst scenario per metric (of {}):\n  {:<22} {:>14}  {:<8} {}\n",
                              e.per_scenario.size(), "metric", "worst value", "unit", "scenario");
  for (int i = 0; i < kNumMetrics; ++i) {
    size_t worst = 0;
    for (size_t k = 1; k < e.per_scenario.size(); ++k) {
      if (MetricAt(e.per_scenario[k], i) > MetricAt(e.per_scenario[worst], i)) worst = k;
    }
    const std::string& name = MetricNames()[i];
    const std::string scenario = worst < names.size() ? Printable(Clip(names[worst], 60)) : "";
    std::string note;
    if (name == "settling_time" && !e.per_scenario[worst].settled) note = " (not settled: penalised value)";
    t += fmt::format("  {:<22} {:>14.6g}  {:<8} {} {}{}\n", name, MetricAt(e.per_scenario[worst], i),
                     MetricUnit(name), worst, scenario, note);
  }
  return t;
}

}  // namespace ringtune
