// ringtune pick REPORT [--point knee|baseline|ID] [--where EXPR] [--minimise NAME] [--all]
//                      [--format gains|json|config] [--out FILE] [--digits N]
//
// Selects front points of a Pareto report (tuner/cli/pick.h) and prints the chosen gains at
// full precision: as --gains text (the default), as a JSON object, or as a complete config
// (the report's own config with those gains), so that `evaluate` and `simulate` reproduce
// the report's numbers exactly. --all lists every match as a table. Which point was chosen is
// said on stderr, so stdout can be used as it is: --gains "$(ringtune pick r.json)".
#include <fmt/format.h>

#include <memory>

#include "ringtune/config/io.h"
#include "ringtune/report/report.h"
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
};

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
  const PointReport report = ReadPointReport(o.report);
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
    if (o.format == "gains") {
      text = GainsListText(p.gains) + "\n";
    } else if (o.format == "json") {
      text = GainsJson(p.gains).dump() + "\n";
    } else {
      nlohmann::json config = report.config;
      config["gains"] = GainsJson(p.gains);
      // The config must load as it is written: check it through the one loader.
      ConfigFromReport(report, {}, &p.gains);
      text = config.dump(2) + "\n";
    }
    std::fprintf(stderr, "pick: %s of %s\n", p.Label().c_str(), o.report.c_str());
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
  cmd->add_option("REPORT", o->report, "A Pareto report (of tune, or sanity --out)")->required();
  AddPointSelectorOptions(cmd, &o->selector);
  cmd->add_flag("--all", o->all, "List every matching point as a table");
  cmd->add_option("--format", o->format,
                  "gains (NAME=VALUE,... for --gains, the default), json, or config (the "
                  "report's config with these gains)");
  cmd->add_option("--out", o->out, "Write to this file instead of stdout");
  AddDigitsOption(cmd, &o->digits);
  cmd->callback([o, status]() { *status = Run(*o); });
}

}  // namespace ringtune
