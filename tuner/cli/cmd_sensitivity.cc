// ringtune sensitivity REPORT [--point knee|baseline|ID] [--family NAME] [--step REL ...]
//                             [--json FILE] [--plot FILE] [--threads N]
// ringtune verify REPORT [--point knee|baseline|ID] [--family NAME] --scenarios N --seed S
//                        [--json FILE] [--threads N]
//
// The checks of a chosen point (ringtune/tune/sensitivity.h, ringtune/tune/verify.h): the
// point is resolved from the report by CheckedPointOf() (pick's selector), the library does
// the work, and the text goes to stdout, the JSON (atomically) to --json, the tornado chart to
// --plot. verify exits 0 when the point holds on the fresh batch and 1 when it does not.
#include <fmt/format.h>

#include <memory>
#include <string>
#include <vector>

#include "ringtune/config/io.h"
#include "ringtune/config/json.h"
#include "ringtune/eval/batch.h"
#include "ringtune/report/checks.h"
#include "ringtune/tune/sensitivity.h"
#include "ringtune/tune/verify.h"
#include "tuner/cli/cli.h"
#include "tuner/cli/commands.h"
#include "tuner/cli/pick.h"

namespace ringtune {

namespace {

/// The point a check runs on, with the config it runs under.
struct ResolvedPoint {
  Config config;  ///< the report's config with the point's gains
  ReportPoint point;
  long scenarios = 0;  ///< the report's batch size
  CheckedPoint from;
};

/// The point --point (default: the knee) names in `report_path`, as pick resolves it; with
/// --family NAME, in that family of a compare report.
ResolvedPoint CheckedPointOf(const char* command, const std::string& report_path,
                             const std::string& point, const std::string& family) {
  std::string text;
  try {
    text = ReadInputFile(report_path, "report '" + report_path + "': cannot read it: ");
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
  // pick's reader: a compare report needs --family, and --family a compare report.
  const PointReport report = ParsePointReport(text, report_path, family);
  const std::string label_suffix = family.empty() ? "" : " of family " + family;
  PointSelector selector;
  selector.point = point;
  const ReportPoint& p = SelectOnePoint(report, selector);
  ResolvedPoint r{ConfigFromReport(report, {}, &p.gains), p, report.scenarios,
                  CheckedPoint{report_path, p.Label() + label_suffix, p.id}};
  std::fprintf(stderr, "%s: %s of %s\n", command, r.from.label.c_str(), report_path.c_str());
  return r;
}

struct SensitivityCliOptions {
  std::string report;
  std::string point;
  std::string family;
  std::vector<double> steps;
  std::string json;
  std::string plot;
  int threads = 0;
};

int RunSensitivity(const SensitivityCliOptions& o) {
  if (!o.json.empty()) CheckWritable(o.json, {o.report}, "--json");
  if (!o.plot.empty()) CheckWritable(o.plot, {o.report, o.json}, "--plot");
  if (!o.json.empty() && !o.plot.empty() && o.json == o.plot) {
    throw UsageError("--json and --plot name the same file '" + o.json + "'");
  }
  const ResolvedPoint rp = CheckedPointOf("sensitivity", o.report, o.point, o.family);
  SensitivityOptions so;
  for (double s : o.steps) {
    if (!(s > 0.0 && s < 1.0)) {
      throw UsageError(fmt::format("--step: {} is not a relative step in (0, 1)", s));
    }
  }
  if (!o.steps.empty()) so.steps = o.steps;
  so.threads = o.threads > 0 ? o.threads : DefaultThreads();
  const Batch batch(rp.config, SimdWidth::kAuto);
  SensitivityResult result;
  try {
    result = Sensitivity(rp.config, batch, rp.point.gains, so);
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
  const nlohmann::json doc = SensitivityReportJson(result, rp.from);
  std::fputs(SensitivityText(result, rp.from).c_str(), stdout);
  if (!o.json.empty()) WriteFileAtomic(o.json, doc.dump(2) + "\n");
  if (!o.plot.empty()) {
    PlotSensitivity(doc, o.plot);
    std::fprintf(stderr, "sensitivity: wrote %s\n", o.plot.c_str());
  }
  return kExitOk;
}

struct VerifyCliOptions {
  std::string report;
  std::string point;
  std::string family;
  long scenarios = 0;
  long seed = 0;
  std::string json;
  int threads = 0;
};

int RunVerify(const VerifyCliOptions& o) {
  if (!o.json.empty()) CheckWritable(o.json, {o.report}, "--json");
  const ResolvedPoint rp = CheckedPointOf("verify", o.report, o.point, o.family);
  Config fresh;
  try {
    fresh = FreshBatchConfig(rp.config, o.scenarios, o.seed);
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
  const Batch batch(fresh, SimdWidth::kAuto);
  const VerifyResult result =
      Verify(rp.config, batch, o.seed, rp.point.gains, rp.point.settled, rp.scenarios,
             o.threads > 0 ? o.threads : DefaultThreads());
  std::fputs(VerifyText(result, rp.from).c_str(), stdout);
  if (!o.json.empty()) WriteFileAtomic(o.json, VerifyReportJson(result, rp.from).dump(2) + "\n");
  return result.holds ? kExitOk : kExitFailure;
}

void AddPointOptions(CLI::App* cmd, std::string* point, std::string* family) {
  cmd->add_option("--point", *point,
                  "The point: knee (the default), baseline, or an evaluation id (pick's "
                  "\"id\" column)");
  cmd->add_option("--family", *family,
                  "REPORT is a compare report: the point of this family (gradient, damped, ...)");
}

}  // namespace

void AddSensitivityCommand(CLI::App* app, int* status) {
  auto o = std::make_shared<SensitivityCliOptions>();
  CLI::App* cmd = app->add_subcommand(
      "sensitivity",
      "Local sensitivity of a report point's objectives to each searched gain, and each gain's "
      "margin before settling breaks or a constraint is crossed");
  cmd->add_option("REPORT", o->report, "A tune report (ringtune.pareto/1)")->required();
  AddPointOptions(cmd, &o->point, &o->family);
  cmd->add_option("--step", o->steps,
                  "Relative step of the elasticities, in (0, 1) (default 0.1; repeatable or "
                  "comma-separated for several)")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->type_name("REL");
  cmd->add_option("--json", o->json, "Write the ringtune.sensitivity/1 report to FILE");
  cmd->add_option("--plot", o->plot, "Draw the elasticities as a tornado chart into FILE (PNG)");
  cmd->add_option("--threads", o->threads,
                  "Threads of the evaluations (default: the number of cores)")
      ->check(CLI::Range(1, kMaxThreads));
  cmd->callback([o, status]() { *status = RunSensitivity(*o); });
}

void AddVerifyCommand(CLI::App* app, int* status) {
  auto o = std::make_shared<VerifyCliOptions>();
  CLI::App* cmd = app->add_subcommand(
      "verify",
      "Run a report point and the baseline on a fresh batch drawn from the config's generators; "
      "exit 0 if the point still settles, dominates the baseline and meets the constraints");
  cmd->add_option("REPORT", o->report, "A tune report (ringtune.pareto/1)")->required();
  AddPointOptions(cmd, &o->point, &o->family);
  cmd->add_option("--scenarios", o->scenarios,
                  "Scenarios of the fresh batch, in [1, 100000], shared among the generators")
      ->required();
  cmd->add_option("--seed", o->seed,
                  "Seed of the fresh batch (generator g draws with SEED + g)")
      ->required();
  cmd->add_option("--json", o->json, "Write the ringtune.verify/1 report to FILE");
  cmd->add_option("--threads", o->threads,
                  "Threads of the evaluations (default: the number of cores)")
      ->check(CLI::Range(1, kMaxThreads));
  cmd->callback([o, status]() { *status = RunVerify(*o); });
}

}  // namespace ringtune
