// ringtune pick REPORT [--point knee|baseline|ID] [--where EXPR] [--minimise NAME] [--all]
//                      [--format gains|json|config] [--out FILE] [--digits N] [--round DIGITS]
//                      [--threads N]
//
// Selects front points of a Pareto report (tuner/cli/pick.h) and prints the chosen gains at
// full precision: as --gains text (the default), as a JSON object, or as a complete config
// (the report's own config with those gains), so that `evaluate` and `simulate` reproduce
// the report's numbers exactly. --all lists every match as a table. Which point was chosen is
// said on stderr, so stdout can be used as it is: --gains "$(ringtune pick r.json)"; so are
// why the knee is the knee (when it is taken by default) and, with --round DIGITS, the
// objectives of the rounded gains re-evaluated on the report's config. --format config records
// in the config's description the report, the point and the rule that chose it.
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <memory>

#include "ringtune/config/io.h"
#include "ringtune/eval/batch.h"
#include "ringtune/eval/distributor.h"
#include "ringtune/objectives/metrics.h"
#include "ringtune/report/report.h"
#include "ringtune/tune/problem.h"
#include "ringtune/tune/tune.h"
#include "tuner/cli/cli.h"
#include "tuner/cli/commands.h"
#include "tuner/cli/pick.h"

namespace ringtune {

namespace {

struct PickOptions {
  std::string report;
  PointSelector selector;
  bool all = false;
  std::string format = "gains";
  std::string out;
  int digits = kFullPrecision;
  int round = 0;    ///< --round DIGITS; 0: the gains as reported
  int threads = 0;  ///< for --round's evaluation; 0: DefaultThreads()
};

/// `v` rounded to `digits` significant digits: the double nearest that decimal.
double RoundSignificant(double v, int digits) {
  return std::strtod(fmt::format("{:.{}e}", v, digits - 1).c_str(), nullptr);
}

/// The point's gains, each rounded to `digits` significant digits (a null vref_max stays
/// null). A gain inside its tuner.bounds stays inside: one rounded past a bound is clamped to
/// it, which is said on stderr. A gain already outside (a baseline may be) is only rounded.
Gains RoundedGains(const Gains& g, const Config& config, int digits) {
  Gains out = g;
  for (int i = 0; i < kNumGains; ++i) {
    const double v = GainAt(g, i);
    if (std::isinf(v)) continue;  // vref_max null: no cap
    double r = RoundSignificant(v, digits);
    if (config.tuner.has_bounds[i] && v >= config.tuner.bounds[i].min &&
        v <= config.tuner.bounds[i].max) {
      const GainBounds& b = config.tuner.bounds[i];
      const char* side = nullptr;
      double bound = 0.0;
      if (r < b.min) {
        side = "min";
        bound = b.min;
      } else if (r > b.max) {
        side = "max";
        bound = b.max;
      }
      if (side != nullptr) {
        std::fprintf(stderr,
                     "pick: %s = %s rounds to %s, outside tuner.bounds.%s [%s, %s]: clamped to "
                     "its %s %s\n",
                     GainName(i), fmt::format("{}", v).c_str(), fmt::format("{}", r).c_str(),
                     GainName(i), fmt::format("{}", b.min).c_str(),
                     fmt::format("{}", b.max).c_str(), side, fmt::format("{}", bound).c_str());
        r = bound;
      }
    }
    SetGain(&out, i, r);
  }
  return out;
}

/// The objectives of the rounded gains, evaluated on the report's config as `evaluate` does,
/// against the report's: a table on stderr.
void ReportRounding(const PointReport& report, const ReportPoint& p, const Gains& rounded,
                    int digits, int threads) {
  const Config config = ConfigFromReport(report, {}, &rounded);
  const Batch batch(config, SimdWidth::kAuto);
  const Evaluation e = EvaluateOn(CliDistributor(), batch, config.aggregation, rounded,
                                  threads > 0 ? threads : DefaultThreads());
  std::string t = fmt::format("pick: gains rounded to {} significant digits, re-evaluated on the "
                              "report's config ({} scenarios):\n",
                              digits, batch.size());
  size_t w = 9;  // "objective"
  for (const std::string& n : report.objectives) w = std::max(w, n.size());
  t += fmt::format("  {:<{}}  {:>24}  {:>24}  {:>12}\n", "objective", w, "report", "rounded",
                   "change");
  for (size_t i = 0; i < report.objectives.size(); ++i) {
    const std::string& name = report.objectives[i];
    const double before = p.objectives[i];
    const double after = ReportedObjectiveOf(e, name);
    std::string change;
    if (before != 0.0) {
      change = fmt::format("{:+.3g} %", 100.0 * (after - before) / before);
    } else {
      change = after == 0.0 ? "+0 %" : "n/a";  // relative to 0
    }
    t += fmt::format("  {:<{}}  {:>24}  {:>24}  {:>12}\n", name, w, fmt::format("{}", before),
                     fmt::format("{}", after), change);
  }
  t += fmt::format("  {:<{}}  {:>24}  {:>24}\n", "settled", w,
                   fmt::format("{} of {}", p.settled, report.scenarios),
                   fmt::format("{} of {}", e.settled, batch.size()));
  std::fputs(t.c_str(), stderr);
}

/// The rule that chose the point, for the provenance of --format config.
std::string RuleOf(const PointSelector& s) {
  std::string rule;
  auto add = [&rule](const std::string& part) { rule += (rule.empty() ? "" : " ") + part; };
  if (!s.point.empty()) add("--point " + s.point);
  if (!s.where.empty()) add("--where '" + s.where + "'");
  if (!s.minimise.empty()) add("--minimise " + s.minimise);
  if (rule.empty() || s.point == "knee") {
    const std::string knee = "the knee rule (the default)";
    rule = rule.empty() ? knee : rule + ", " + knee;
  }
  return rule;
}

/// The knee's distance to the ideal point 0, normalised as the knee rule normalises (a
/// minimised objective over its baseline scale).
double NormalisedDistance(const PointReport& r, const ReportPoint& p) {
  double d2 = 0.0;
  for (size_t i = 0; i < r.objectives.size(); ++i) {
    const double f = IsMaximized(r.objectives[i]) ? 1.0 - p.objectives[i] : p.objectives[i];
    const double n = f / r.scales[i];
    d2 += n * n;
  }
  return std::sqrt(d2);
}

/// Why the knee is the knee: the report's rule, and the candidates it left.
void ExplainKnee(const PointReport& r, const ReportPoint& knee) {
  if (!r.knee_rule.empty()) std::fprintf(stderr, "pick: knee rule: %s\n", r.knee_rule.c_str());
  const KneeCandidates c = KneeCandidatesOf(
      r.front.size(), [&](size_t i) { return r.front[i].feasible; },
      [&](size_t i) { return r.front[i].settled; },
      [&](size_t i) { return r.front[i].dominates_baseline; });
  std::vector<const ReportPoint*> candidates;
  for (size_t i : c.index) candidates.push_back(&r.front[i]);
  std::string why = fmt::format(
      "pick: why this point: {} of the {} front points are feasible, {} of those settle the "
      "most scenarios ({} of {})",
      c.feasible, r.front.size(), c.settle_most, c.most_settled, r.scenarios);
  if (c.any_dominates) {
    why += fmt::format(", {} of those dominate the baseline", candidates.size());
  } else {
    why += ", none of those dominates the baseline";
  }
  if (!r.scales.empty()) {
    const ReportPoint* next = nullptr;
    double next_d = 0.0;
    for (const ReportPoint* p : candidates) {
      if (p == &knee) continue;
      const double d = NormalisedDistance(r, *p);
      if (next == nullptr || d < next_d) {
        next = p;
        next_d = d;
      }
    }
    why += fmt::format("; this one is the nearest to the ideal point 0, at normalised distance "
                       "{:.6g}",
                       NormalisedDistance(r, knee));
    if (next != nullptr) {
      why += fmt::format(" (the next nearest, {}, at {:.6g})", next->Label(), next_d);
    } else {
      why += " (the only candidate)";
    }
  }
  std::fprintf(stderr, "%s\n", why.c_str());
}

PointRow RowOf(const PointReport& r, const ReportPoint& p) {
  PointRow row;
  row.label = p.index < 0 ? "base" : std::to_string(p.index);
  row.id = p.id;
  row.gains = p.gains;
  row.objectives = p.objectives;
  row.settled = p.settled;
  row.scenarios = r.scenarios;
  if (p.index < 0) row.flags = "baseline gains";
  if (p.knee) row.flags += "knee ";
  if (p.dominates_baseline) row.flags += "dominates-baseline ";
  if (p.index >= 0 && !p.feasible) row.flags += "infeasible ";
  for (const std::string& f : p.flags) row.flags += f + " ";
  return row;
}

int Run(const PickOptions& o) {
  if (o.format != "gains" && o.format != "json" && o.format != "config") {
    throw UsageError("--format: '" + o.format + "' is not gains, json or config");
  }
  if (!o.out.empty()) CheckWritable(o.out, {o.report}, "--out");
  if (o.all && o.round > 0) {
    throw UsageError("--round rounds the gains of one point; drop --all");
  }
  const PointReport report = ReadPointReport(o.report, o.selector.family);
  const std::string of_family = report.family.empty() ? "" : ", family " + report.family;
  std::string text;
  if (o.all) {
    if (o.format != "gains") {
      throw UsageError("--all lists the matches as a table; --format " + o.format +
                       " needs one point (drop --all)");
    }
    // --all without a selector lists the whole front, not the knee.
    PointSelector s = o.selector;
    std::vector<const ReportPoint*> points;
    if (!s.given()) {
      for (const ReportPoint& p : report.front) points.push_back(&p);
    } else {
      points = SelectPoints(report, s);
    }
    std::vector<PointRow> rows;
    for (const ReportPoint* p : points) rows.push_back(RowOf(report, *p));
    text = PointsTable(report.objectives, rows, o.digits);
    std::fprintf(stderr, "pick: %zu of %zu front points\n", points.size(), report.front.size());
  } else {
    const ReportPoint& p = SelectOnePoint(report, o.selector, true);
    Gains gains = p.gains;
    if (o.round > 0) gains = RoundedGains(p.gains, ConfigFromReport(report, {}, &p.gains), o.round);
    if (o.format == "gains") {
      text = GainsListText(gains) + "\n";
    } else if (o.format == "json") {
      text = GainsJson(gains).dump() + "\n";
    } else {
      nlohmann::json config = report.config;
      config["gains"] = GainsJson(gains);
      std::string provenance = fmt::format(
          "gains picked from report '{}'{}: {}, chosen by {}", o.report, of_family,
          p.index < 0 ? std::string("the baseline (no evaluation id)")
                      : fmt::format("evaluation id {} (pareto[{}])", p.id, p.index),
          RuleOf(o.selector));
      if (o.round > 0) provenance += fmt::format("; rounded to {} digits", o.round);
      const std::string before =
          config.contains("description") && config.at("description").is_string()
              ? config.at("description").get<std::string>()
              : "";
      config["description"] = before.empty() ? provenance : before + "\n" + provenance;
      // The config must load as it is written: check it through the one loader.
      ConfigFromReport(report, {}, &gains);
      text = config.dump(2) + "\n";
    }
    std::fprintf(stderr, "pick: %s of %s%s\n", p.Label().c_str(), o.report.c_str(),
                 of_family.c_str());
    if (!o.selector.given() && p.knee) ExplainKnee(report, p);
    if (o.round > 0) ReportRounding(report, p, gains, o.round, o.threads);
  }
  if (o.out.empty()) {
    std::fputs(text.c_str(), stdout);
  } else {
    WriteFileAtomic(o.out, text);
  }
  return kExitOk;
}

}  // namespace

void AddPickCommand(CLI::App* app, int* status) {
  auto o = std::make_shared<PickOptions>();
  CLI::App* cmd = app->add_subcommand(
      "pick", "Select front points of a report; print their gains (text, JSON or a config)");
  cmd->add_option("REPORT", o->report,
                  "A Pareto report (of tune, or sanity --out), or a compare report with --family")
      ->required();
  AddPointSelectorOptions(cmd, &o->selector);
  cmd->add_flag("--all", o->all, "List every matching point as a table");
  cmd->add_option("--format", o->format,
                  "gains (NAME=VALUE,... for --gains, the default), json, or config (the "
                  "report's config with these gains)");
  cmd->add_option("--out", o->out, "Write to this file instead of stdout");
  AddDigitsOption(cmd, &o->digits);
  cmd->add_option("--round", o->round,
                  "Round the gains to DIGITS significant digits (within tuner.bounds), "
                  "re-evaluate them on the report's config and show each objective's change; "
                  "the rounded gains are printed and written")
      ->check(CLI::Range(1, 17));
  cmd->add_option("--threads", o->threads,
                  "Threads of --round's evaluation (default: the number of cores)")
      ->check(CLI::Range(1, kMaxThreads));
  cmd->callback([o, status]() { *status = Run(*o); });
}

}  // namespace ringtune
